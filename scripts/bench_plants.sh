#!/usr/bin/env bash
# The two tracking plants side by side (issue 19): scenes/plants-mountain.yaml,
# plants-desert.yaml and plants-desert-slippery.yaml (100 pairs, full and flat plans, each driven
# by the kinematic and the bullet plant), one thread each, with our tracking protocol; mountain and
# desert again with the authors' (tracking.protocol authors); then the 1000-pair desert batch with
# the bullet plant on 2 threads (the 10-minute target). Prints per variant the statuses, the
# tracking error (median and mean), the plant's real-time factor, and report.md's paired
# comparisons (each flat variant against the full one of the same plant).
# Usage: scripts/bench_plants.sh [OUT_DIR]   (default /tmp/uneven-plants; it is replaced)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/uneven-plants}
export UNEVEN_SHARED_DIR=${UNEVEN_SHARED_DIR:-$root/../shared}
rm -rf "$out"
mkdir -p "$out"
for scene in plants-mountain plants-desert plants-desert-slippery; do
  "$root/build/uneven" bench "$root/scenes/$scene.yaml" --jobs 1 --quiet --out "$out/$scene"
done
for scene in plants-mountain plants-desert; do
  "$root/build/uneven" bench "$root/scenes/$scene.yaml" --jobs 1 --quiet \
    --set tracking.protocol=authors --out "$out/$scene-authors"
done
/usr/bin/time -f "%e" -o "$out/desert-1000-bullet.time" "$root/build/uneven" bench \
  "$root/scenes/desert-1000.yaml" --jobs 2 --quiet --set tracking.plant=bullet \
  --out "$out/desert-1000-bullet"
python3 - "$out" <<'PY'
import csv, statistics, sys
from collections import Counter
out = sys.argv[1]
print("| scene | variant | ok | diverged | infeasible | error median mm | mean mm [95 % interval] | real time x (median) |")
print("|---|---|---|---|---|---|---|---|")
scenes = ("plants-mountain", "plants-desert", "plants-desert-slippery", "plants-mountain-authors",
          "plants-desert-authors", "desert-1000-bullet")
for scene in scenes:
    rows = list(csv.DictReader(open(f"{out}/{scene}/runs.csv")))
    summary = {r["variant"]: r for r in csv.DictReader(open(f"{out}/{scene}/summary.csv"))}
    for variant in summary:
        rs = [r for r in rows if r["variant"] == variant]
        st = Counter(r["status"] for r in rs)
        err = [float(r["tracking_error_mean_m"]) for r in rs if r["tracking_error_mean_m"]]
        print(f"| {scene} | {variant} | {st['ok']} | {st['tracking_diverged']} | {st['infeasible']} "
              f"| {1000 * statistics.median(err):.1f} | {1000 * statistics.mean(err):.1f} "
              f"[{1000 * float(summary[variant]['tracking_error_mean_ci_lo_m']):.1f}, "
              f"{1000 * float(summary[variant]['tracking_error_mean_ci_hi_m']):.1f}] "
              f"| {summary[variant]['track_realtime_factor_median']} |")
print()
print("desert-1000 with the bullet plant on 2 threads:", open(f"{out}/desert-1000-bullet.time").read().strip(), "s wall")
for scene in scenes[:-1]:
    text = open(f"{out}/{scene}/report.md").read()
    start = text.find("## Paired comparisons")
    print(f"\n{scene}:\n" + text[start:text.find("\nFiles:", start)].strip())
PY
