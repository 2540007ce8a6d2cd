#!/usr/bin/env bash
# Back-end benchmark (issue 5): front end + back end on the shared scenes' random pairs, for both
# solver drivers and both terrain models. Prints one block per configuration.
# Usage: scripts/bench_planner.sh [PAIRS] [AUGLAG_PAIRS] [STATE_SPACE]
#   STATE_SPACE: dubins (default, forward only) or reeds_shepp (the front end may reverse)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
pairs=${1:-200}
auglag_pairs=${2:-50}
space=${3:-dubins}
for scene in mountain desert; do
  for model in full flat; do
    echo "### $scene, $space, driver phr, terrain_model $model ($pairs pairs)"
    "$root/build/bench_planner" "$root/scenes/$scene.yaml" --pairs "$pairs" --set "backend.terrain_model=$model" \
      --set "frontend.state_space=$space"
    echo "### $scene, $space, driver auglag, terrain_model $model ($auglag_pairs pairs)"
    "$root/build/bench_planner" "$root/scenes/$scene.yaml" --pairs "$auglag_pairs" --set backend.driver=auglag \
      --set "backend.terrain_model=$model" --set "frontend.state_space=$space"
  done
done
