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
# `uneven bench` (the batch over all pairs) is not built yet: plan the scenario's first pair.
./build/uneven plan scenes/default.yaml --pair 0
