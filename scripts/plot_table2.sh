#!/usr/bin/env bash
# The Table II figure (issue 31; the paper's Fig. 7 in kind): every method on one pair of the
# mountain scene, their trajectories over the terrain and their body-frame profiles against the
# limits, into results/figures/table2/. Usage: bash scripts/plot_table2.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/uneven" bench "$root/scenes/table2-figure.yaml" --out "$out/run" --jobs 1 --quiet \
  --save-trajectories
mkdir -p "$root/results/figures/table2"
/usr/bin/python3 "$root/scripts/plot_run.py" "$out/run" --pair 0 --out "$root/results/figures/table2"
cp "$out/run/runs.csv" "$root/results/figures/table2/runs.csv"
