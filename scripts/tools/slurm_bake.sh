#!/usr/bin/env bash
# A farm bake on Slurm: volskin plan, one job array of `volskin bake --task`
# (a task exiting 75, worth retrying, is run again up to 3 times), and a merge
# job that runs once every task succeeded.
#
#   scripts/tools/slurm_bake.sh INPUTS... -o DIR [--chunk N] [--wait] [bake options]
#
# --chunk N: frames a task bakes at most (default 100). --wait: return when the
# merge job has ended, with its exit code. VOLSKIN names the volskin binary
# (default: volskin on PATH); SBATCH_ARGS adds options to both sbatch calls
# (e.g. "--partition=bake --time=1:00:00"). Prints the two job ids.
set -euo pipefail

chunk=100 wait=0 out="" args=()
while (($#)); do
  case "$1" in
    --chunk) chunk="$2"; shift 2 ;;
    --chunk=*) chunk="${1#--chunk=}"; shift ;;
    --wait) wait=1; shift ;;
    -o|--output) out="$2"; args+=(-o "$2"); shift 2 ;;
    --output=*) out="${1#--output=}"; args+=("$1"); shift ;;
    *) args+=("$1"); shift ;;
  esac
done
if [[ -z "$out" ]]; then
  echo "usage: $0 INPUTS... -o DIR [--chunk N] [--wait] [bake options]" >&2
  exit 2
fi
volskin="$(command -v "${VOLSKIN:-volskin}")" || { echo "$0: no volskin binary (set VOLSKIN)" >&2; exit 2; }
read -r -a extra <<< "${SBATCH_ARGS:-}"

planned="$("$volskin" plan "${args[@]}" --chunk "$chunk")"
tasks="${planned%% *}"
dir="$(cd "$out" && pwd)"
manifest="$dir/plan.jsonl"
echo "$planned"

# Each task: volskin's exit code, but 75 (EX_TEMPFAIL: disk full, interrupted) tried again.
task_cmd="for try in 1 2 3; do \"$volskin\" bake -q --skip-existing --task \$SLURM_ARRAY_TASK_ID \"$manifest\"; rc=\$?; [ \$rc -ne 75 ] && exit \$rc; sleep 5; done; exit 75"
array="$(sbatch --parsable "${extra[@]}" --job-name=volskin-bake --array="0-$((tasks - 1))" \
  --output="$dir/slurm-%A_%a.out" --wrap="$task_cmd")"
array="${array%%;*}"
merge_opts=(--parsable "${extra[@]}" --job-name=volskin-merge --dependency="afterok:$array"
  --kill-on-invalid-dep=yes --output="$dir/slurm-merge-%j.out")
if ((wait)); then
  echo "bake array $array, merge job waited for"
  sbatch "${merge_opts[@]}" --wait --wrap="\"$volskin\" merge \"$dir\""
else
  merge="$(sbatch "${merge_opts[@]}" --wrap="\"$volskin\" merge \"$dir\"")"
  echo "bake array $array, merge job ${merge%%;*}"
fi
