#!/usr/bin/env bash
# One-command set-up: installs the Debian packages, builds in Release, installs uneven (default
# /usr/local), and runs the main job on the bundled default scenario (scenes/default.yaml).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
# Installed like a tool: uneven on PATH, with its configurations, scenes and plotting scripts
# under /usr/local/share/uneven (a prefix of your own: UNEVEN_PREFIX=~/.local).
prefix=${UNEVEN_PREFIX:-/usr/local}
sudo_cmd=()
if [ ! -w "$prefix" ] && [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" cmake --install "${UNEVEN_BUILD_DIR:-$root/build}" --prefix "$prefix" >/dev/null
echo "setup: installed $prefix/bin/uneven; running the default scenario"
cd "$root"
"$prefix/bin/uneven" map --terrain scenes/default.yaml
# The batch over the scenario's pairs: planning, tracking, runs.csv and summary.csv.
"$prefix/bin/uneven" bench scenes/default.yaml
