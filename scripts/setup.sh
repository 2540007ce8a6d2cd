#!/usr/bin/env bash
# One-command set-up: installs the Debian packages, builds in Release, and runs the main job on
# the bundled default scenario (scenes/default.yaml).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
echo "setup: build done; running the default scenario"
cd "$root"
./build/uneven map --terrain scenes/default.yaml
# The batch over the scenario's pairs: planning, tracking, runs.csv and summary.csv.
./build/uneven bench scenes/default.yaml
