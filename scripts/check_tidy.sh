#!/usr/bin/env bash
# Checks the naming rules of .clang-tidy (STYLE.md) on every tracked C++ source that the build
# compiles (clang-tidy 14, Debian 12; about two minutes on two cores). Needs a configured build
# folder with compile_commands.json: build/ (scripts/build.sh) or $1.
# Exit 1 lists the findings.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${1:-$root/build}
ct=$(command -v clang-tidy-14 || command -v clang-tidy || true)
if [ -z "$ct" ]; then
  echo "check_tidy: clang-tidy not found (scripts/install_deps.sh installs it)" >&2
  exit 1
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "check_tidy: $build/compile_commands.json not found: build first (bash scripts/build.sh)" >&2
  exit 1
fi
# The sources the build compiles (the fuzz harnesses only with -DUNEVEN_FUZZ=ON), headers through them.
mapfile -t files < <(python3 - "$build/compile_commands.json" <<'PY'
import json, os, subprocess, sys
compiled = {os.path.realpath(e["file"]) for e in json.load(open(sys.argv[1]))}
tracked = subprocess.run(["git", "ls-files", "*.cpp"], capture_output=True, text=True, check=True)
for f in tracked.stdout.split():
    if os.path.realpath(f) in compiled:
        print(f)
PY
)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! printf '%s\n' "${files[@]}" | xargs -P "${UNEVEN_BUILD_JOBS:-2}" -n 4 "$ct" -p "$build" --quiet >"$log" 2>&1; then
  grep -E 'error:|warning:' "$log" | sort -u >&2 || cat "$log" >&2
  echo "check_tidy: findings above (rules: .clang-tidy)" >&2
  exit 1
fi
echo "check_tidy: ${#files[@]} sources follow .clang-tidy"
