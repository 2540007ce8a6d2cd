#!/usr/bin/env bash
# Submits a sharded benchmark to Slurm: the map once, then N shards as a job array, then the merge
# (and the gate, given a thresholds file), each after the previous one succeeded.
#   bash scripts/slurm/submit.sh SCENARIO.yaml OUT_DIR N [THRESHOLDS.yaml]
# Prints the three job ids. Set UNEVEN to the binary when uneven is not on the nodes' PATH, and
# sbatch options (partition, time) through SBATCH_* variables or #SBATCH lines of your own.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:?usage: submit.sh SCENARIO.yaml OUT_DIR N [THRESHOLDS.yaml]}
out=${2:?usage: submit.sh SCENARIO.yaml OUT_DIR N [THRESHOLDS.yaml]}
n=${3:?usage: submit.sh SCENARIO.yaml OUT_DIR N [THRESHOLDS.yaml]}
scenario=$(realpath "$scenario")
mkdir -p "$out"
out=$(realpath "$out")
map=$(sbatch --parsable --chdir "$out" "$here/map.sh" "$scenario")
array=$(sbatch --parsable --chdir "$out" --dependency="afterok:$map" --array="1-$n" \
  "$here/bench_array.sh" "$scenario" "$out")
merge=$(sbatch --parsable --chdir "$out" --dependency="afterok:$array" "$here/merge.sh" "$out" "$n" \
  ${4:+"$(realpath "$4")"})
echo "map $map array $array merge $merge"
