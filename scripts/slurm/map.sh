#!/usr/bin/env bash
#SBATCH --job-name=uneven-map
#SBATCH --output=uneven-map-%j.out
# Builds (or validates) the scenario's mapping cache once, before the shards start:
#   sbatch scripts/slurm/map.sh SCENARIO.yaml
set -euo pipefail
scenario=${1:?usage: sbatch map.sh SCENARIO.yaml}
exec "${UNEVEN:-uneven}" map --terrain "$scenario" --jobs "${SLURM_CPUS_PER_TASK:-0}"
