#!/usr/bin/env bash
# Checks that the C++ sources are formatted (.clang-format); lists those that are not and exits 1.
# Usage: scripts/check-format.sh [FILE...]   (see scripts/format.sh)
set -euo pipefail
exec "$(dirname "$0")/format.sh" --check "$@"
