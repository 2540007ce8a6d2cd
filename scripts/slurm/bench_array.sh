#!/usr/bin/env bash
#SBATCH --job-name=uneven-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=uneven-shard-%A_%a.out
# One shard of a sharded benchmark, as one task of a Slurm job array:
#   sbatch --array=1-N scripts/slurm/bench_array.sh SCENARIO.yaml OUT_DIR
# Array task K of N runs the pairs with pair_id mod N == K - 1 into OUT_DIR/shard-K. Requeue-safe:
# --resume continues a shard that was killed and starts one that never ran. --jobs follows the
# allocation (--cpus-per-task). submit.sh chains the map, the array and the merge.
set -euo pipefail
scenario=${1:?usage: sbatch --array=1-N bench_array.sh SCENARIO.yaml OUT_DIR}
out=${2:?usage: sbatch --array=1-N bench_array.sh SCENARIO.yaml OUT_DIR}
k=${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=1-N)}
n=${SLURM_ARRAY_TASK_COUNT:?submit as a job array (sbatch --array=1-N)}
exec "${UNEVEN:-uneven}" bench "$scenario" --jobs "${SLURM_CPUS_PER_TASK:-0}" \
  --shard "$k/$n" --out "$out/shard-$k" --resume --quiet
