#!/usr/bin/env bash
# A sweep run in slices gives the same report as one sweep. A reduced `capel eval` runs
# whole, then in N slices (`--shard I/N`) under GNU parallel, then as a Slurm job array
# (scripts/slurm/submit-eval.sh) on a single-node Slurm started here; `capel eval merge`
# of the slices must give runs.csv and summary.md byte-identical to the whole sweep's.
# The Slurm merge job also completes its directory (datasets, effects.md, Fig. 6): every
# file but the timings must then be the whole sweep's.
#
#   .ci/sharded-sweep.sh CAPEL
#
# Needs GNU parallel; the Slurm part needs root, slurm-wlm and munge (skipped without
# them, unless CI is set). The daemons (munged, slurmctld, slurmd) run as a private
# cluster: their key, sockets, ports, state, spool and logs are under one temporary
# directory, and they are stopped by their pid files when the script ends.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "usage: .ci/sharded-sweep.sh CAPEL" >&2; exit 2; }
capel=$(realpath "$1")
[ -x "$capel" ] || { echo "no capel binary at $1" >&2; exit 2; }

scenarios=(domains/furniture/box-handle.scenario domains/furniture/latches.scenario)
opts=(--datasets 1 --k "5,9" --inits 1 --strategies "capel-simul,action-only" -n 200 --planning-reps 1)
expected_runs=8 # 2 scenarios x 1 dataset x 2 strategies x 2 K x 1 init
n=3

tmp=$(mktemp -d /tmp/capel-sharded.XXXXXX)
chmod 755 "$tmp" # munged, running as the munge user, must reach its socket in here
started=()        # pid files of the daemons this script started, in start order
jobs_to_cancel=() # Slurm jobs to cancel before the daemons stop
fail() { echo "FAIL: $*" >&2; exit 1; }
t0=$SECONDS
lap() { echo "[$((SECONDS - t0)) s] $*"; }

# Stops the daemons by their pid files (last started first) and removes the temporary
# directory unless the script failed.
cleanup() {
  local status=$? i pidfile pid
  if [ ${#started[@]} -gt 0 ]; then
    if [ ${#jobs_to_cancel[@]} -gt 0 ]; then scancel "${jobs_to_cancel[@]}" 2>/dev/null || true; fi
    for ((i = ${#started[@]} - 1; i >= 0; i--)); do
      pidfile=${started[i]}
      pid=$(cat "$pidfile" 2>/dev/null) || continue
      kill "$pid" 2>/dev/null || continue
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
      if kill -0 "$pid" 2>/dev/null; then
        echo "pid $pid ($pidfile) did not stop in 10 s: killed" >&2
        kill -9 "$pid" 2>/dev/null || true
      fi
    done
    echo "stopped the daemons of ${started[*]}"
  fi
  if [ "$status" -eq 0 ]; then
    rm -rf "$tmp"
  else
    for log in "$tmp"/munge/munged.log "$tmp"/slurm/*.log "$tmp"/slurm-sweep/logs/*.out; do
      [ -f "$log" ] || continue
      echo "--- $log (last 30 lines)" >&2
      tail -n 30 "$log" >&2
    done
    echo "kept $tmp" >&2
  fi
  exit "$status"
}
trap cleanup EXIT

# DIR: its runs.csv and summary.md are the whole sweep's bytes.
same_report() {
  local f
  for f in runs.csv summary.md; do
    cmp "$tmp/whole/$f" "$1/$f" || fail "$1/$f differs from the unsharded sweep's"
  done
  echo "ok: $1: runs.csv and summary.md byte-identical to the unsharded sweep's"
}

# DIR: every file of the whole sweep but its run files and timings.csv (which hold
# timings), the datasets and plots too, is there with the same bytes.
same_sweep() {
  local f count=0
  while IFS= read -r f; do
    cmp "$tmp/whole/$f" "$1/$f" || fail "$1/$f differs from the unsharded sweep's"
    count=$((count + 1))
  done < <(cd "$tmp/whole" && find . -type f ! -path './runs/*' ! -name timings.csv | sort)
  [ "$count" -gt 10 ] || fail "the unsharded sweep wrote only $count files"
  echo "ok: $1: all $count files of the unsharded sweep (datasets, report, plots) byte-identical"
}

# DIR...: the slices ran disjoint sets of runs, each non-empty, together the whole sweep.
partition() {
  local d all=()
  for d in "$@"; do
    local names=()
    mapfile -t names < <(cd "$d/runs" && ls -- *.json 2>/dev/null)
    [ ${#names[@]} -gt 0 ] || fail "slice $d ran no run"
    all+=("${names[@]}")
  done
  local dup
  dup=$(printf '%s\n' "${all[@]}" | sort | uniq -d)
  [ -z "$dup" ] || fail "runs in more than one slice: $dup"
  diff <(printf '%s\n' "${all[@]}" | sort) <(cd "$tmp/whole/runs" && ls -- *.json) \
    || fail "the slices' runs are not the whole sweep's"
  echo "ok: the $# slices ran disjoint runs, ${#all[@]} in all"
}

echo "reduced sweep: ${scenarios[*]} ${opts[*]}; $n slices"
"$capel" eval "${scenarios[@]}" "${opts[@]}" -o "$tmp/whole" 2>"$tmp/whole.err" \
  || { cat "$tmp/whole.err" >&2; fail "the unsharded sweep failed"; }
runs=$(tail -n +2 "$tmp/whole/runs.csv" | wc -l)
[ "$runs" -eq "$expected_runs" ] || fail "the unsharded sweep has $runs runs, not $expected_runs"
lap "unsharded sweep: $runs runs"

# GNU parallel: N slices at once, one thread each.
[[ $(parallel --version 2>/dev/null) == "GNU parallel"* ]] || fail "GNU parallel is not installed"
slices=()
for ((i = 0; i < n; i++)); do slices+=("$tmp/parallel/$i"); done
parallel --will-cite --halt now,fail=1 -j "$n" -q \
  "$capel" eval "${scenarios[@]}" "${opts[@]}" --jobs 1 --shard "{}/$n" -o "$tmp/parallel/{}" \
  ::: $(seq 0 $((n - 1))) || fail "a slice failed under GNU parallel"
partition "${slices[@]}"
"$capel" eval merge "${slices[@]}" -o "$tmp/parallel/merged"
same_report "$tmp/parallel/merged"
lap "GNU parallel: $n slices merged"

# Slurm: a single-node cluster on this host.
missing=()
for tool in munged mungekey slurmctld slurmd sbatch srun scontrol scancel sinfo; do
  command -v "$tool" >/dev/null 2>&1 || [ -x "/usr/sbin/$tool" ] || missing+=("$tool")
done
if [ "$(id -u)" -ne 0 ] || [ ${#missing[@]} -gt 0 ]; then
  why="needs root and slurm-wlm and munge${missing[*]:+ (missing: ${missing[*]})}"
  [ -z "${CI:-}" ] || fail "the Slurm test $why"
  echo "skipped the Slurm test: it $why"
  exit 0
fi
export PATH="$PATH:/usr/sbin"

# A free TCP port on localhost from $1 on (two CI runs on one host get their own).
free_port() {
  local p=$1
  while (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; do p=$((p + 1)); done
  echo "$p"
}
# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local limit=$1 start=$SECONDS
  shift
  until "$@" >/dev/null 2>&1; do
    [ $((SECONDS - start)) -lt "$limit" ] || return 1
    sleep 0.5
  done
}

m=$tmp/munge s=$tmp/slurm
mkdir -p "$m" "$s/state" "$s/spool"
chown munge:munge "$m"
chmod 755 "$m"
runuser -u munge -- mungekey --create --keyfile="$m/munge.key"
runuser -u munge -- munged --socket="$m/munge.socket" --key-file="$m/munge.key" \
  --pid-file="$m/munged.pid" --log-file="$m/munged.log" --seed-file="$m/munged.seed" \
  || fail "munged did not start"
started+=("$m/munged.pid")
munge -S "$m/munge.socket" -n | unmunge -S "$m/munge.socket" >/dev/null \
  || fail "munge cannot encode and decode a credential"

host=$(hostname -s)
ctl_port=$(free_port 6817)
d_port=$(free_port $((ctl_port + 1)))
export SLURM_CONF=$s/slurm.conf
cat >"$SLURM_CONF" <<EOF
# A single-node cluster on $host for .ci/sharded-sweep.sh.
ClusterName=capelci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
AuthType=auth/munge
AuthInfo=socket=$m/munge.socket
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=30 State=UP
EOF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
started+=("$s/slurmctld.pid")
wait_for 30 scontrol ping || fail "slurmctld does not answer (scontrol ping)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
started+=("$s/slurmd.pid")
node_idle() { [ "$(sinfo -h -n "$host" -o %t)" = idle ]; }
wait_for 30 node_idle || fail "node $host is not idle: $(sinfo -h -n "$host" -o '%t %E')"
out=$(timeout 60 srun -N1 -n1 hostname) || fail "srun hostname failed"
[ "$out" = "$(hostname)" ] || fail "srun hostname printed '$out', not '$(hostname)'"
lap "Slurm up on $host (ports $ctl_port, $d_port): srun hostname printed $out"

# The job array and its merge job, as a user submits them.
sweep=$tmp/slurm-sweep
ids=$(CAPEL=$capel scripts/slurm/submit-eval.sh "$n" "$sweep" "${scenarios[@]}" -- "${opts[@]}")
read -r array merge <<<"$ids"
jobs_to_cancel=("$array" "$merge")
echo "submitted array job $array and merge job $merge"
states() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c | xargs; }
finished() {
  local info
  info=$(scontrol -o show job "$merge") && ! [[ $info =~ JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING) ]]
}
wait_for 300 finished || fail "the merge job did not finish in 300 s: array $(states "$array"), merge $(states "$merge")"
[ "$(states "$array")" = "$n COMPLETED" ] || fail "array job: $(states "$array")"
[ "$(states "$merge")" = "1 COMPLETED" ] || fail "merge job: $(states "$merge")"
jobs_to_cancel=()
slurm_slices=()
for ((i = 0; i < n; i++)); do slurm_slices+=("$sweep/slices/$i"); done
partition "${slurm_slices[@]}"
same_report "$sweep"
same_sweep "$sweep"
lap "Slurm: array of $n slices and the merge job completed"
