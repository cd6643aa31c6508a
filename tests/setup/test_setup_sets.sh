#!/usr/bin/env bash
# scripts/setup.sh's package sets: --runtime is what building and running the programs needs
# (no test-only package: no GoogleTest, Chromium, clang, Slurm), and the default set holds it.
# Usage: tests/setup/test_setup_sets.sh SOURCE_DIR
set -euo pipefail
src="$1"
runtime="$(bash "$src/scripts/setup.sh" --runtime --list)"
all="$(bash "$src/scripts/setup.sh" --list)"
fail() { echo "FAIL: $*" >&2; exit 1; }
for p in build-essential cmake libeigen3-dev libnlopt-cxx-dev nlohmann-json3-dev libcli11-dev libplplot-dev plplot-driver-cairo; do
  grep -qx "$p" <<<"$runtime" || fail "--runtime lacks $p"
done
for p in libgtest-dev libbenchmark-dev chromium clang clang-format pybind11-dev slurm-wlm; do
  grep -qx "$p" <<<"$runtime" && fail "--runtime holds the test-only package $p"
  grep -qx "$p" <<<"$all" || fail "the default set lacks $p"
done
while read -r p; do grep -qx "$p" <<<"$all" || fail "the default set lacks the runtime package $p"; done <<<"$runtime"
if bash "$src/scripts/setup.sh" --bogus --list 2>/dev/null; then fail "an unknown argument was accepted"; fi
grep -q 'scripts/setup.sh --runtime' "$src/scripts/run-default.sh" || fail "run-default.sh does not use --runtime"
echo "setup sets: $(wc -l <<<"$runtime") runtime packages of $(wc -l <<<"$all")"
