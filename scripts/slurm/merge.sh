#!/usr/bin/env bash
#SBATCH --job-name=uneven-merge
#SBATCH --output=uneven-merge-%j.out
# Merges the N shards of OUT_DIR into OUT_DIR/merged and, given a thresholds file, gates it:
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sh OUT_DIR N [THRESHOLDS.yaml]
# uneven merge refuses a set with a missing or interrupted shard (exit 1), so a partial run never
# passes the gate.
set -euo pipefail
out=${1:?usage: merge.sh OUT_DIR N [THRESHOLDS.yaml]}
n=${2:?usage: merge.sh OUT_DIR N [THRESHOLDS.yaml]}
shards=()
for k in $(seq 1 "$n"); do shards+=("$out/shard-$k"); done
"${UNEVEN:-uneven}" merge "${shards[@]}" --out "$out/merged"
if [ -n "${3:-}" ]; then "${UNEVEN:-uneven}" check "$out/merged" --thresholds "$3"; fi
