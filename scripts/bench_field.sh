#!/usr/bin/env bash
# Field-scale benchmark (issue 15): scenes/field200.yaml (a generated 200 x 200 m terrain in a
# UTM-like frame, 50 random pairs >= 30 m apart, default configuration) run twice on 2 threads:
# cold (an empty tile folder) and warm (the tiles the cold run saved). Prints, per run, the wall
# time, peak RSS, success over the pairs whose endpoints a robot can stand on, and plan times.
# Usage: [SCENARIO=scenes/field-mountain.yaml] scripts/bench_field.sh [OUT_DIR] [UNEVEN_BINARY]
#          [uneven bench options, e.g. --set K=V]
#   SCENARIO: the field scene (default scenes/field200.yaml; also field200-dem, field-mountain,
#   field-desert: scripts/make_field_scene.sh writes their terrains).
#   OUT_DIR defaults to /tmp/uneven-field (it is replaced); the binary to build/uneven (another
#   build's binary gives a before/after pair measured in one session); further arguments go to
#   both runs (e.g. --set mapping.tile_cells=4 to compare tile shapes).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/uneven-field}
uneven=${2:-$root/build/uneven}
shift $(($# < 2 ? $# : 2))
bash "$root/scripts/make_field_scene.sh" "$uneven"
rm -rf "$out"
mkdir -p "$out"
for run in cold warm; do
  /usr/bin/time -f "%e %M" -o "$out/$run.time" "$uneven" bench \
    "$root/${SCENARIO:-scenes/field200.yaml}" --out "$out/$run" --jobs 2 \
    --set "mapping.cache_dir=$out/cache" "$@" >"$out/$run.log" 2>&1
  grep -E "^tiles " "$out/$run.log" || true
done
python3 - "$out" <<'PY'
import csv, statistics, sys
out = sys.argv[1]
print("| run | wall s | peak RSS MB | ok / standable pairs | plan ms median (all rows) | p95 | front ms median | back ms median |")
print("|---|---|---|---|---|---|---|---|")
for run in ("cold", "warm"):
    wall, rss_kb = open(f"{out}/{run}.time").read().split()
    rows = list(csv.DictReader(open(f"{out}/{run}/runs.csv")))
    standable = [r for r in rows if r["status"] not in ("invalid_start", "invalid_goal")]
    ok = [r for r in standable if r["status"] == "ok"]
    plan = sorted(float(r["plan_ms"]) for r in rows)
    p95 = plan[min(len(plan) - 1, int(round(0.95 * (len(plan) - 1))))]
    med = lambda key: statistics.median(float(r[key]) for r in rows)
    print(f"| {run} | {float(wall):.1f} | {int(rss_kb) / 1024:.0f} | {len(ok)} / {len(standable)} "
          f"({100 * len(ok) / max(1, len(standable)):.1f} %) | {statistics.median(plan):.0f} | {p95:.0f} | "
          f"{med('front_end_ms'):.0f} | {med('back_end_ms'):.0f} |")
PY
