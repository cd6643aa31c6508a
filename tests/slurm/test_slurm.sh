#!/usr/bin/env bash
# ctest slurm.submit: scripts/slurm/submit-study.sh against a real one-node Slurm on localhost
# (scripts/slurm/local-cluster.sh; Debian's slurm-wlm and munge, installed by scripts/setup.sh).
#  1. studies/grid.json as 4 shards + the merge: the merged summary.csv is byte-identical to a
#     one-machine egress-study run.
#  2. tests/slurm/design_cancel.json (3000 runs) as 4 shards: shard 2 is cancelled while it runs (its journal
#     has rows, its summary.csv does not exist), the merge job is then cancelled by Slurm (its
#     dependency can never be met); shard 2 is resubmitted alone (--only 2, it resumes) and the
#     merged summary.csv is again byte-identical to a one-machine run.
# Without the packages the test fails with a message (it is never skipped).
# Usage: test_slurm.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1" bin="$2"
for p in munged slurmctld slurmd sbatch squeue scancel scontrol; do
  command -v "$p" >/dev/null || { echo "FAIL: $p not found: install slurm-wlm and munge (bash scripts/setup.sh)" >&2; exit 1; }
done
work="$(mktemp -d /tmp/egress-slurm-XXXXXX)"
cluster="$work/cluster"
cleanup() { "$src/scripts/slurm/local-cluster.sh" stop "$cluster" || true; rm -rf "$work"; }
trap cleanup EXIT
eval "$("$src/scripts/slurm/local-cluster.sh" start "$cluster")"
export SLURM_CONF

state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
# Waits (at most $2 s) until job $1 has left the queue; prints its final state.
wait_job() {
  local id="$1" limit="$2" t=0
  while squeue -h -j "$id" 2>/dev/null | grep -q .; do
    sleep 0.5; t=$((t + 1))
    if [ $t -gt $((limit * 2)) ]; then echo "FAIL: job $id still queued after $limit s" >&2; squeue >&2; exit 1; fi
  done
  state "$id"
}
ids() { tail -1 "$1/jobs.txt"; }  # "array A merge M shards N ..."

# 1. The grid, 4 shards.
"$bin/egress-study" "$src/studies/grid.json" -j 2 --quiet --out "$work/grid_ref" >/dev/null
"$src/scripts/slurm/submit-study.sh" "$src/studies/grid.json" --shards 4 --cpus 1 --out "$work/grid" --bin "$bin"
read -r _ array _ merge _ <<<"$(ids "$work/grid")"
s="$(wait_job "$merge" 300)"
[ "$s" = COMPLETED ] || { echo "FAIL: merge job $merge ended $s" >&2; cat "$work/grid/logs/"*.log >&2; exit 1; }
cmp "$work/grid_ref/summary.csv" "$work/grid/merged/summary.csv"
[ -s "$work/grid/merged/report.html" ] || { echo "FAIL: no report of the merged study" >&2; exit 1; }
echo "ok: grid.json, 4 Slurm shards merged: summary.csv byte-identical; report written"

# 2. Cancel a running shard, resubmit it alone.
design="$src/tests/slurm/design_cancel.json"
"$bin/egress-study" "$design" -j 2 --quiet --out "$work/sample_ref" >/dev/null
"$src/scripts/slurm/submit-study.sh" "$design" --shards 4 --cpus 1 --out "$work/sample" --bin "$bin"
read -r _ array _ merge _ <<<"$(ids "$work/sample")"
journal="$work/sample/shards/2/journal.csv"
for _ in $(seq 3000); do  # until shard 2 has finished some runs (at most 60 s)
  [ -f "$journal" ] && [ "$(wc -l <"$journal")" -gt 20 ] && break
  sleep 0.02
done
scancel "${array}_2"
s="$(wait_job "${array}_2" 60)"
[ "$s" = CANCELLED ] || { echo "FAIL: shard 2 ended $s before it could be cancelled (a faster machine: a longer design is needed)" >&2; exit 1; }
[ ! -f "$work/sample/shards/2/summary.csv" ] || { echo "FAIL: shard 2 finished before the cancel" >&2; exit 1; }
s="$(wait_job "$merge" 120)"
[ "$s" != COMPLETED ] || { echo "FAIL: the merge ran without shard 2" >&2; exit 1; }
rows="$(($(wc -l <"$journal") - 1))"
echo "ok: shard 2 cancelled with $rows runs in its journal; the merge job ended $s"
"$src/scripts/slurm/submit-study.sh" "$design" --shards 4 --cpus 1 --out "$work/sample" --bin "$bin" --only 2
read -r _ array2 _ merge2 _ <<<"$(ids "$work/sample")"
s="$(wait_job "$merge2" 300)"
[ "$s" = COMPLETED ] || { echo "FAIL: merge job $merge2 ended $s" >&2; cat "$work/sample/logs/"*.log >&2; exit 1; }
grep -q '"runs_resumed": [1-9]' "$work/sample/shards/2/manifest.json" || { echo "FAIL: shard 2 did not resume" >&2; cat "$work/sample/shards/2/manifest.json" >&2; exit 1; }
cmp "$work/sample_ref/summary.csv" "$work/sample/merged/summary.csv"
echo "ok: design_cancel.json: shard 2 resumed alone, merged summary.csv byte-identical"
