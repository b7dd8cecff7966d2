#!/usr/bin/env bash
# `capel eval` as a Slurm job array, and the job that joins its slices.
#
# Array task I of N runs `capel eval --shard I/N` into OUT/slices/I. The same script
# with `--merge N` joins the N slices into OUT with `capel eval merge` (the same
# runs.csv and summary.md as one unsharded sweep), then runs `capel eval` with the
# same arguments there, which finds every run done and adds what needs the datasets
# (data/, effects.md, Fig. 6): OUT then holds what one sweep would write. Submit both,
# the merge after every task succeeded:
#
#   N=8 S="domains/furniture/box-handle.scenario domains/furniture/latches.scenario"
#   id=$(sbatch --parsable --array=0-$((N-1)) scripts/slurm/eval-array.sh OUT $S [-- EVAL-OPTION...])
#   sbatch --dependency=afterok:${id%%;*} --kill-on-invalid-dep=yes \
#     scripts/slurm/eval-array.sh --merge $N OUT $S [-- EVAL-OPTION...]
#
# `scripts/slurm/submit-eval.sh N OUT SCENARIO... [-- EVAL-OPTION...]` does both and
# writes the jobs' logs to OUT/logs/.
#
# Arguments
#   OUT              the sweep directory; slice I goes to OUT/slices/I
#   SCENARIO...      the scenario files, as for `capel eval`
#   -- EVAL-OPTION   options of `capel eval` (`--datasets 1 --k 5,9 ...`), the same for
#                    every task and the merge; not -o, --shard or --jobs, which this
#                    script sets
# The array is `--array=0-(N-1)` (a `%M` throttle is fine, a step is not): N is the
# array's size. To rerun some slices only, set N: `CAPEL_SLICES=8 sbatch --array=3,5
# ...` (run files a slice already wrote are kept), then submit the merge again. Paths
# are relative to the directory sbatch ran in, which must be on a file system every
# node shares.
#
# Environment
#   CAPEL            the capel binary (default: `capel` on PATH, else
#                    target/release/capel in the submission directory)
#   CAPEL_SLICES     N, when the array is not 0-(N-1)
# Each job runs on the CPUs of its task (`sbatch -c C`, default 1: `--jobs C`). Every
# slice collects the datasets itself (the same seeds, the same bytes).
#
#SBATCH --job-name=capel-eval
#SBATCH --cpus-per-task=1
#SBATCH --output=capel-eval-%A_%a.out
set -euo pipefail

die() { echo "eval-array.sh: $*" >&2; exit 2; }

cd "${SLURM_SUBMIT_DIR:-.}"
if [ -z "${CAPEL:-}" ]; then
  if command -v capel >/dev/null 2>&1; then CAPEL=capel; else CAPEL=$PWD/target/release/capel; fi
fi
[ -x "$CAPEL" ] || command -v "$CAPEL" >/dev/null 2>&1 || die "no capel binary at \`$CAPEL\` (set CAPEL)"

merge=
if [ "${1:-}" = "--merge" ]; then
  [ $# -ge 4 ] || die "usage: eval-array.sh --merge N OUT SCENARIO... [-- EVAL-OPTION...]"
  merge=$2
  [[ $merge =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, not \`$merge\`"
  shift 2
fi
[ $# -ge 2 ] || die "usage: sbatch --array=0-(N-1) eval-array.sh OUT SCENARIO... [-- EVAL-OPTION...]"
out=$1
shift
scenarios=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  scenarios+=("$1")
  shift
done
[ $# -gt 0 ] && shift
[ ${#scenarios[@]} -gt 0 ] || die "no scenario given"
cpus=${SLURM_CPUS_PER_TASK:-1}

if [ -n "$merge" ]; then
  slices=()
  for ((i = 0; i < merge; i++)); do
    [ -d "$out/slices/$i/runs" ] || die "slice $i of $merge is missing: no $out/slices/$i/runs"
    slices+=("$out/slices/$i")
  done
  "$CAPEL" eval merge "${slices[@]}" -o "$out"
  exec "$CAPEL" eval "${scenarios[@]}" "$@" --jobs "$cpus" -o "$out"
fi

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task: submit with sbatch --array=0-(N-1)"
i=$SLURM_ARRAY_TASK_ID
if [ -n "${CAPEL_SLICES:-}" ]; then
  n=$CAPEL_SLICES
  [[ $n =~ ^[1-9][0-9]*$ ]] || die "CAPEL_SLICES must be a positive integer, not \`$n\`"
  [ "$i" -lt "$n" ] || die "array task $i is not a slice of $n (CAPEL_SLICES)"
else
  n=${SLURM_ARRAY_TASK_COUNT:?}
  if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((n - 1)) ] \
    || [ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]; then
    die "the array must be 0-$((n - 1)) without a step (it is ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}:${SLURM_ARRAY_TASK_STEP:-?}); or set CAPEL_SLICES=N"
  fi
fi
echo "capel eval slice $i/$n on $(hostname) with $cpus CPUs"
exec "$CAPEL" eval "${scenarios[@]}" "$@" --shard "$i/$n" --jobs "$cpus" -o "$out/slices/$i"
