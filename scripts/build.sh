#!/usr/bin/env bash
# Configures and builds uneven in Release into build/ (or $UNEVEN_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${UNEVEN_BUILD_DIR:-$root/build}
jobs=${UNEVEN_BUILD_JOBS:-2}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${UNEVEN_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build" -j "$jobs"
