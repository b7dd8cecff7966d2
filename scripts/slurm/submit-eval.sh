#!/usr/bin/env bash
# Submits a `capel eval` sweep in N slices: a job array of scripts/slurm/eval-array.sh
# and the job that merges the slices into OUT once every task succeeded (cancelled if
# one fails); OUT then holds what one `capel eval SCENARIO... EVAL-OPTION... -o OUT`
# would write. Prints the two job ids. The jobs' logs go to OUT/logs/.
#
#   scripts/slurm/submit-eval.sh N OUT SCENARIO... [-- EVAL-OPTION...]
#   scripts/slurm/submit-eval.sh 8 results domains/furniture/*.scenario
#
# Further sbatch options come from sbatch's own environment variables (SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...); CAPEL as in eval-array.sh.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: submit-eval.sh N OUT SCENARIO... [-- EVAL-OPTION...]" >&2; exit 2; }
n=$1 out=$2
shift 2
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "submit-eval.sh: N must be a positive integer, not \`$n\`" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/logs"
array=$(sbatch --parsable --array="0-$((n - 1))" --output="$out/logs/slice-%a.out" \
  "$here/eval-array.sh" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --job-name=capel-eval-merge --output="$out/logs/merge.out" \
  "$here/eval-array.sh" --merge "$n" "$out" "$@")
echo "${array} ${merge%%;*}"
