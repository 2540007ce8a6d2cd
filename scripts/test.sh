#!/usr/bin/env bash
# Runs the whole test suite (CTest + GoogleTest): installs what is missing, builds, tests.
# Extra arguments go to ctest (e.g. -R Cache, -L test_mapping).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${UNEVEN_BUILD_DIR:-$root/build}
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j "${UNEVEN_TEST_JOBS:-2}" "$@"
