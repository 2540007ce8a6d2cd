#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (build-fuzz/) and runs each for SECONDS (default 30)
# on a scratch copy of its committed seed corpus (tests/fuzz/corpus/<target>/). Any crash, leak
# or sanitizer report fails the script; the reproducer is left in build-fuzz/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DUNEVEN_FUZZ=ON -DUNEVEN_BUILD_TESTS=OFF \
  -DUNEVEN_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
targets="config pairs_csv trajectory_csv cache cloud"
cmake --build "$build" -j "${UNEVEN_BUILD_JOBS:-2}" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done)
cd "$build"
for t in $targets; do
  mkdir -p "work-$t"
  echo "fuzz_$t: ${seconds} s"
  ./"fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$build/crash-$t-" \
    "work-$t" "$root/tests/fuzz/corpus/$t" 2>"fuzz_$t.log" || { tail -40 "fuzz_$t.log"; echo "fuzz_$t FAILED"; exit 1; }
  grep -E '^Done|number_of_executed_units' "fuzz_$t.log" | sed "s/^/  /"
done
