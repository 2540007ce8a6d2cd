#!/usr/bin/env bash
# The README's first figure: eight planned trajectories over the default hills (height shading,
# non-traversable cells, colour = speed), from `uneven bench scenes/first-look.yaml`, into
# results/figures/first-look/ (trajectories.png and the run's runs.csv beside it).
# Usage: bash scripts/plot_first_look.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/uneven" bench "$root/scenes/first-look.yaml" --out "$out/run" --jobs 2 --quiet \
  --save-trajectories
dest="$root/results/figures/first-look"
mkdir -p "$dest"
/usr/bin/python3 "$root/scripts/plot_run.py" "$out/run" --out "$out/figures" >/dev/null
cp "$out/figures/trajectories.png" "$dest/trajectories.png"
cp "$out/run/runs.csv" "$dest/runs.csv"
echo "plot_first_look: $dest/trajectories.png"
