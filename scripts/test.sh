#!/usr/bin/env bash
# Sets up, builds (Release) and runs every test. Usage: scripts/test.sh [--sanitize]
# Warnings are errors (EGRESS_WERROR=ON) unless the environment sets EGRESS_WERROR=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
werror="${EGRESS_WERROR:-ON}"
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-sanitize
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEGRESS_SANITIZE=ON -DEGRESS_BUILD_BENCH=OFF \
    -DEGRESS_WERROR="$werror"
else
  dir=build
  # Tests and benchmarks on explicitly: scripts/run-default.sh configures the same folder without.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DEGRESS_WERROR="$werror" -DEGRESS_BUILD_TESTS=ON \
    -DEGRESS_BUILD_BENCH=ON
fi
cmake --build "$dir" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
