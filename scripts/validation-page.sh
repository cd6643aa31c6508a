#!/usr/bin/env bash
# Regenerates docs/validation.md from the physics cases of the test suite (tests/validation).
# With --check: regenerates into a temporary file and fails if docs/validation.md differs
# (CI), printing the difference. Usage: scripts/validation-page.sh [--check] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
dir="${1:-build}"
[ -f "$dir/CMakeCache.txt" ] || cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$dir" -j"$(nproc)" --target test_validation >/dev/null
page="$PWD/docs/validation.md"
if [ $check = 1 ]; then page="$(mktemp)"; fi
EGRESS_VALIDATION_PAGE="$page" "$dir/tests/test_validation" >/dev/null
if [ $check = 1 ]; then
  if ! diff -u docs/validation.md "$page"; then
    echo "docs/validation.md is not current: run bash scripts/validation-page.sh and commit it" >&2
    rm -f "$page"
    exit 1
  fi
  rm -f "$page"
  echo "docs/validation.md is current"
else
  echo "wrote docs/validation.md"
fi
