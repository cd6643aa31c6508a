#!/usr/bin/env bash
# ctest parallel.shards: the GNU parallel lines of docs/study.md ("On a cluster", the block after
# "<!-- tested: parallel -->"), run as written in a folder where ./build and studies/ are this
# build and source; the merged summary.csv must be byte-identical to a one-machine run.
# Usage: test_parallel.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1" bin="$2"
command -v parallel >/dev/null || { echo "FAIL: GNU parallel not found: install parallel (bash scripts/setup.sh)" >&2; exit 1; }
work="$(mktemp -d /tmp/egress-parallel-XXXXXX)"
trap 'rm -rf "$work"' EXIT
lines="$(awk '/<!-- tested: parallel -->/ {f = 1; next} f && /^```sh/ {g = 1; next} g && /^```/ {exit} g' "$src/docs/study.md")"
[ -n "$lines" ] || { echo "FAIL: no tested parallel block in docs/study.md" >&2; exit 1; }
ln -s "$bin" "$work/build"
ln -s "$src/studies" "$work/studies"
cd "$work"
echo "$lines"
bash -euo pipefail -c "$lines" >/dev/null
"$bin/egress-study" "$src/studies/grid.json" -j 2 --quiet --out "$work/ref" >/dev/null
cmp "$work/ref/summary.csv" "$work/results/m151_grid_merged/summary.csv"
echo "ok: the documented GNU parallel lines give the one-machine summary.csv byte for byte"
