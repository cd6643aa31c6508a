#!/usr/bin/env bash
# Formats the C++ sources with clang-format and .clang-format (Google style, 100 columns).
# Usage: scripts/format.sh [--check] [FILE...]
#   no FILE: every *.cpp, *.hpp, *.h, *.cc file tracked by git
#   --check: change nothing; list the files that are not formatted and exit 1 if there are any
#            (scripts/check-format.sh)
# The formatter: $CLANG_FORMAT, else clang-format-14, else clang-format. The reference version is
# 14 (Debian 12); another version may break some lines differently.
set -euo pipefail
cd "$(dirname "$0")/.."

check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi

cf="${CLANG_FORMAT:-}"
if [ -z "$cf" ]; then
  for candidate in clang-format-14 clang-format; do
    if command -v "$candidate" >/dev/null 2>&1; then
      cf="$candidate"
      break
    fi
  done
fi
if [ -z "$cf" ] || ! command -v "$cf" >/dev/null 2>&1; then
  echo "format.sh: clang-format not found (Debian: apt-get install clang-format; or set CLANG_FORMAT)" >&2
  exit 2
fi
version="$("$cf" --version | sed -n 's/.*version \([0-9]*\)\..*/\1/p')"
if [ "$version" != "14" ]; then
  echo "format.sh: warning: $cf is version ${version:-unknown}, the reference is 14" >&2
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc')
fi

if [ "$check" = 0 ]; then
  "$cf" -i --style=file "${files[@]}"
  exit 0
fi
unformatted=()
for f in "${files[@]}"; do
  "$cf" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if [ ${#unformatted[@]} -gt 0 ]; then
  printf 'not formatted (scripts/format.sh fixes them):\n' >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
