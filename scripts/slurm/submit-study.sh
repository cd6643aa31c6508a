#!/usr/bin/env bash
# Submits an egress-study design to Slurm: a job array of N shards (egress-study --shard K/N,
# each resumable) and a merge job that runs when the whole array has succeeded
# (--dependency=afterok), then writes the report of the merged study.
#
#   scripts/slurm/submit-study.sh DESIGN [--shards N] [--out DIR] [--cpus C] [--only K]
#                                 [--bin DIR] [-- SBATCH_OPTION...]
#
#   --shards N  number of shards (default 4); size them so that one runs for minutes
#               (docs/study.md, "On a cluster")
#   --out DIR   where everything goes (default results/<design file name>_slurm): DIR/shards/K
#               (each shard's study folder), DIR/merged (the merged study and its report.html),
#               DIR/logs (the jobs' output)
#   --cpus C    cores per shard, egress-study -j C (default 2)
#   --only K    resubmit shard K alone (after it failed or was cancelled): it resumes from its
#               journal, and a new merge job waits for it; the other shards are kept
#   --bin DIR   where egress-study and egress-report are (default: build/ of this checkout)
#   -- ...      the rest goes to both sbatch calls (partition, account, time limit, ...)
#
# Prints the array and merge job ids (also written to DIR/jobs.txt) and where the results and
# the report will be. Exit 0 when both jobs were submitted. The merge refuses shards of another
# design or incomplete shards (egress-study merge), so a wrong or partial DIR/shards never merges.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
design="" shards=4 out="" cpus=2 only="" bin="$root/build"
sbatch_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --cpus) cpus="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --) shift; sbatch_extra=("$@"); break ;;
    -*) echo "submit-study.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$design" ] || { echo "submit-study.sh: one design only" >&2; exit 2; }; design="$1"; shift ;;
  esac
done
[ -n "$design" ] || { echo "usage: submit-study.sh DESIGN [--shards N] [--out DIR] [--cpus C] [--only K] [-- sbatch options]" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit-study.sh: --shards $shards: a positive integer" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || { echo "submit-study.sh: --cpus $cpus: a positive integer" >&2; exit 2; }
if [ -n "$only" ] && ! { [[ "$only" =~ ^[1-9][0-9]*$ ]] && [ "$only" -le "$shards" ]; }; then
  echo "submit-study.sh: --only $only: a shard number in 1..$shards" >&2; exit 2
fi
[ -f "$design" ] || { echo "submit-study.sh: $design: no such design file" >&2; exit 2; }
for p in egress-study egress-report; do
  [ -x "$bin/$p" ] || { echo "submit-study.sh: $bin/$p not found (build first, or --bin DIR)" >&2; exit 2; }
done
command -v sbatch >/dev/null || { echo "submit-study.sh: sbatch not found (is this a Slurm login node?)" >&2; exit 2; }
design="$(cd "$(dirname "$design")" && pwd)/$(basename "$design")"
[ -n "$out" ] || out="results/$(basename "$design" .json)_slurm"
mkdir -p "$out/shards" "$out/logs"
out="$(cd "$out" && pwd)"
# Every shard is run with --resume: a first run starts its journal, a rerun continues it.
array="1-$shards"
[ -z "$only" ] || array="$only"
array_id="$(sbatch --parsable --job-name=egress-shards --array="$array" --cpus-per-task="$cpus" \
  --output="$out/logs/shard_%a.log" "${sbatch_extra[@]}" \
  --wrap="'$bin/egress-study' '$design' --shard \${SLURM_ARRAY_TASK_ID}/$shards -j $cpus --quiet --resume --out '$out/shards/'\${SLURM_ARRAY_TASK_ID}")"
array_id="${array_id%%;*}"
merge_id="$(sbatch --parsable --job-name=egress-merge --dependency=afterok:"$array_id" \
  --kill-on-invalid-dep=yes --cpus-per-task=1 --output="$out/logs/merge.log" "${sbatch_extra[@]}" \
  --wrap="'$bin/egress-study' merge \$(seq -f '$out/shards/%g' 1 $shards) --out '$out/merged' && '$bin/egress-report' '$out/merged'")"
merge_id="${merge_id%%;*}"
printf 'array %s merge %s shards %s%s\n' "$array_id" "$merge_id" "$shards" \
  "${only:+ only $only}" >> "$out/jobs.txt"
echo "submitted: shards job array $array_id (tasks $array), merge job $merge_id (after the array succeeds)"
echo "shard folders: $out/shards/K (logs: $out/logs/shard_K.log)"
echo "merged study: $out/merged/summary.csv; report: $out/merged/report.html"
echo "a failed or cancelled shard K: $0 $design --shards $shards --cpus $cpus --out $out --bin $bin --only K"
