#!/usr/bin/env bash
# Regenerates the optimiser figures quoted in README.md and docs/optimize.md (the blocks between
# "<!-- generated: NAME -->" and "<!-- end generated -->") from runs of studies/driver.json and
# studies/driver_robust.json (about a minute on 2 cores). With --check: fails if a block is not
# what the runs give (CI), printing the current text. With --scan: also reruns the exhaustive
# scan of studies/driver_robust.json (about 10 minutes; CI does not, but --check fails when the
# file changed since the scan block was made).
# Usage: scripts/optimize-page.sh [--check] [--scan] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
check=()
scan=0
while [ $# -gt 0 ]; do
  case "$1" in
    --check) check=(--check); shift ;;
    --scan) scan=1; shift ;;
    *) break ;;
  esac
done
dir="${1:-build}"
[ -f "$dir/CMakeCache.txt" ] || cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$dir" -j"$(nproc)" --target egress-optimize optimize-page >/dev/null
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
optimize() {  # the run's log is shown only if it fails
  "$dir/egress-optimize" "$@" --quiet >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
}
optimize studies/driver.json --out "$tmp/driver"
optimize studies/driver_robust.json --out "$tmp/robust"
args=(--driver "$tmp/driver" --robust "$tmp/robust")
if [ $scan = 1 ]; then
  optimize studies/driver_robust.json --scan 4 --out "$tmp/scan"
  args+=(--scan "$tmp/scan")
fi
if ! "$dir/optimize-page" "${check[@]}" "${args[@]}" README.md docs/optimize.md; then
  if [ ${#check[@]} -gt 0 ]; then echo "not current: run bash scripts/optimize-page.sh and commit" >&2; fi
  exit 1
fi
if [ ${#check[@]} -gt 0 ]; then echo "the optimiser figures in README.md and docs/optimize.md are current"; fi
