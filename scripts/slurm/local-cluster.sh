#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, from Debian's packages (munge, slurmctld,
# slurmd), that runs the default bench as an N-shard job array plus its merge (submit.sh) and
# checks that the merged results.csv equals a local bench's, timing columns aside
# (docs/cluster.md).
#
#   bash scripts/slurm/local-cluster.sh [--shards N] [--interrupt S | --time MIN] [--keep]
#     [-- BENCH_ARGS...]
#
# N defaults to 4. The bench is `build/basereact bench --no-figures BENCH_ARGS` (the binary:
# $BASEREACT). --interrupt S sends SIGTERM to the array's job steps S seconds after its first
# element started (scancel --signal=TERM: what the time limit's --signal does), checks that the
# interrupted shards exit 143 and that the merge is cancelled, then resubmits with --resume.
# --time MIN does the same through a real time limit of MIN minutes on the array's elements
# (sbatch --time; bench-array.sbatch asks for SIGTERM 120 s before it).
# --keep keeps the scratch directory (it is kept anyway when something failed).
#
# Everything lives in a scratch directory ${TMPDIR:-/tmp}/basereact-slurm.XXXXXX: the config,
# munge's key, socket and seed, the daemons' state, spool, logs and pid files, and the bench's
# output. Every daemon started here is stopped on exit, on failure too; a run whose script has
# died left its daemons, which the next run stops through their pid files. Needs root (the
# daemons, apt-get). Exit status 0 only when every step passed and the tables are equal.
set -euo pipefail

export PATH=$PATH:/usr/sbin:/sbin  # munged, slurmctld, slurmd live there
repo=$(cd "$(dirname "$0")/../.." && pwd)
here=$repo/scripts/slurm
base=${TMPDIR:-/tmp}
marker=.basereact-local-cluster  # a scratch directory of this script, and only those, has it

usage() {
  echo "usage: local-cluster.sh [--shards N] [--interrupt S | --time MIN] [--keep]" \
    "[-- BENCH_ARGS...]" >&2
  exit 2
}

shards=4
interrupt=""
time_limit=""
keep=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --shards) [[ $# -ge 2 ]] || usage; shards=$2; shift 2 ;;
    --interrupt) [[ $# -ge 2 ]] || usage; interrupt=$2; shift 2 ;;
    --time) [[ $# -ge 2 ]] || usage; time_limit=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || usage
[[ -z $interrupt || $interrupt =~ ^[0-9]+$ ]] || usage
[[ -z $time_limit || $time_limit =~ ^[1-9][0-9]*$ ]] || usage
[[ -z $interrupt || -z $time_limit ]] || usage
bench_args=(--no-figures "$@")
export BASEREACT=${BASEREACT:-$repo/build/basereact}
[[ -x $BASEREACT ]] || { echo "local-cluster: no $BASEREACT: bash scripts/build.sh" >&2; exit 2; }
wait_limit=${BR_SLURM_WAIT:-1800}  # seconds the jobs may take before the run fails

say() { echo "== local-cluster: $*"; }
fail() {
  echo "== local-cluster: FAILED: $*" >&2
  exit 1
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

# The packages, when missing (idempotent; as root). No service is started by us through them:
# on a systemd machine the packages start their own daemons from /etc, which do not meet ours
# (other socket, ports and config).
install_packages() {
  local missing=0 c
  for c in munged mungekey munge slurmctld slurmd sbatch srun squeue sinfo scontrol scancel; do
    command -v "$c" >/dev/null || missing=1
  done
  ((missing)) || return 0
  say "installing slurm-wlm and munge (Debian packages)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
    >/dev/null
}

# Stops the daemons of scratch directory $1 through their pid files, slurmd first and munged last
# (the Slurm daemons authenticate through it while they shut down). A pid is only signalled when
# its command line names the directory, so a recycled pid is left alone.
stop_daemons() {
  local dir=$1 name pid i
  for name in slurmd slurmctld munged; do
    [[ -f $dir/run/$name.pid ]] || continue
    pid=$(cat "$dir/run/$name.pid")
    [[ $pid =~ ^[0-9]+$ ]] || continue
    grep -qaF "$dir" "/proc/$pid/cmdline" 2>/dev/null || continue
    kill -TERM "$pid" 2>/dev/null || continue
    for ((i = 0; i < 100; ++i)); do
      [[ -d /proc/$pid ]] || break
      sleep 0.1
    done
    if [[ -d /proc/$pid ]]; then kill -KILL "$pid" 2>/dev/null || true; fi
    echo "stopped $name (pid $pid)"
  done
}

# Cancels every job of the cluster of scratch directory $1 while its daemons still run (so its
# job steps end with them) and waits for them to leave the queue, 20 s at most.
cancel_jobs() {
  local conf=$1/etc/slurm.conf i
  [[ -f $1/run/slurmctld.pid && -f $conf ]] || return 0
  SLURM_CONF=$conf scancel --quiet --user="$(id -un)" 2>/dev/null || return 0
  for ((i = 0; i < 40; ++i)); do
    [[ -z $(SLURM_CONF=$conf squeue -h 2>/dev/null) ]] && break
    sleep 0.5
  done
}

# Earlier runs whose script is gone (killed, machine stopped mid-run): stop what they left and
# remove their directories. A run whose script is still alive is left alone.
stop_stale() {
  local dir owner
  for dir in "$base"/basereact-slurm.*; do
    [[ -f $dir/$marker ]] || continue
    owner=$(cat "$dir/$marker")
    if [[ $owner =~ ^[0-9]+$ && -d /proc/$owner ]] && grep -qa local-cluster "/proc/$owner/cmdline"
    then
      continue
    fi
    say "an earlier run left $dir: cancelling its jobs, stopping its daemons"
    cancel_jobs "$dir"
    stop_daemons "$dir"
    rm -rf "$dir"
  done
}

# Two free TCP ports on loopback for slurmctld and slurmd (another run may hold the first pair).
free_port() {
  local p=$1
  while (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; do p=$((p + 2)); done
  echo "$p"
}

write_config() {
  local host node
  host=$(hostname -s)
  # slurmd -C: this node as slurmd sees it (CPUs, boards, sockets, cores, threads, memory)
  node=$(slurmd -C | head -n 1)
  [[ $node == NodeName=* ]] || fail "slurmd -C printed '$node'"
  ctld_port=$(free_port 16817)
  slurmd_port=$(free_port $((ctld_port + 1)))
  cat >"$S/etc/slurm.conf" <<EOF
# written by scripts/slurm/local-cluster.sh: one node, no cgroups, no accounting database
ClusterName=basereact
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$S/run/munge.sock
CredType=cred/munge
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/run/slurmctld.pid
SlurmdPidFile=$S/run/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# a sandbox without cgroups: processes tracked through /proc, no task binding or containment
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobContainerType=job_container/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# finished jobs stay visible to squeue --states=all and scontrol for 10 minutes (no sacct here)
MinJobAge=600
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

show_logs() {
  local f
  for f in "$S"/log/*.log; do
    [[ -f $f ]] || continue
    echo "--- tail of $f"
    tail -n 20 "$f"
  done
}

start_daemons() {
  # munged wants every directory up to its socket searchable by all (mktemp made S 0700)
  chmod 755 "$S" "$S/run"
  mungekey --create --keyfile="$S/etc/munge.key"
  munged --socket="$S/run/munge.sock" --key-file="$S/etc/munge.key" \
    --log-file="$S/log/munged.log" --pid-file="$S/run/munged.pid" \
    --seed-file="$S/etc/munged.seed" || { show_logs; fail "munged did not start"; }
  munge -S "$S/run/munge.sock" -n | unmunge -S "$S/run/munge.sock" >/dev/null ||
    { show_logs; fail "munge cannot decode its own credential"; }
  slurmctld -f "$S/etc/slurm.conf" || { show_logs; fail "slurmctld did not start"; }
  slurmd -f "$S/etc/slurm.conf" || { show_logs; fail "slurmd did not start"; }
  local i state=""
  for ((i = 0; i < 60; ++i)); do
    state=$(sinfo -h -o %t 2>/dev/null || true)
    [[ $state == idle ]] && break
    sleep 1
  done
  [[ $state == idle ]] || { show_logs; fail "the node is '$state', not idle, after 60 s"; }
  say "cluster up: munged $(cat "$S/run/munged.pid"), slurmctld $(cat "$S/run/slurmctld.pid")," \
    "slurmd $(cat "$S/run/slurmd.pid"); ports $ctld_port/$slurmd_port"
  sinfo
}

cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  if [[ -n ${S:-} && -d $S ]]; then
    cancel_jobs "$S"
    stop_daemons "$S"
    if ((rc == 0 && !keep)); then rm -rf "$S"; else echo "scratch directory kept: $S"; fi
  fi
  exit "$rc"
}

# Polls until none of the jobs $1 (comma-separated) is pending or running; prints squeue whenever it changes.
# Job states come from squeue, and from scontrol once they are done (no slurmdbd: no sacct).
wait_jobs() {
  local ids=$1 start table last="" t0
  t0=$(now)
  start=$(date +%s)
  while :; do
    # no elapsed-time column: a new table is printed when a state changes, not every second
    table=$(squeue --states=all -j "$ids" -S i -o '%.10i %.16j %.10T %.18R' 2>/dev/null || true)
    if [[ $table != "$last" ]]; then
      echo "[+$(since "$t0") s]"
      echo "$table"
      last=$table
    fi
    [[ -z $(squeue -h -j "$ids" -t PENDING,RUNNING,CONFIGURING,COMPLETING 2>/dev/null) ]] && break
    (($(date +%s) - start < wait_limit)) || fail "the jobs $ids still run after $wait_limit s"
    sleep 0.5
  done
}

# submit.sh's output -> the variables array and merge; $1: submit.sh's options, then the bench's
submit() {
  local out options
  read -r -a options <<<"$1"
  shift
  out=$(bash "$here/submit.sh" --shards "$shards" --cpus-per-task 1 "${options[@]}" "$S/out" \
    -- "$@")
  echo "$out"
  array=$(awk '$1 == "array" { print $2 }' <<<"$out")
  merge=$(awk '$1 == "merge" { print $2 }' <<<"$out")
  [[ -n $array && -n $merge ]] || fail "submit.sh printed no job ids"
}

# Waits until the array's first element runs, then S seconds, then SIGTERM to the job steps of
# the running elements; the pending ones run in full.
interrupt_array() {
  local i
  for ((i = 0; i < 600; ++i)); do
    [[ -n $(squeue -h -j "$array" -t RUNNING 2>/dev/null) ]] && break
    sleep 0.1
  done
  sleep "$interrupt"
  # only the running elements by their ids: a pending one would be signalled by scancel's retry
  # once it runs
  local running
  running=$(squeue -h -j "$array" -t RUNNING -o %i | tr '\n' ' ')
  say "scancel --signal=TERM $running(their job steps, as --signal=TERM@120 does)"
  # shellcheck disable=SC2086  # one argument per job id
  scancel --signal=TERM $running || say "scancel exited $? (the shards' statuses are checked)"
}

job_state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1; }

show_outputs() {
  local f
  for f in "$S"/out/logs/shard-*.out "$S"/out/logs/merge.out; do
    [[ -f $f ]] || continue
    echo "--- $(basename "$f") (the per-run progress lines left out)"
    grep -v -E '^\[ *[0-9]+/[0-9]+\]' "$f" || true
  done
}

# Every shard's and the merge's status file holds 0 or 1 (the policy of bench-array.sbatch).
check_statuses() {
  local i s
  for ((i = 1; i <= shards; ++i)); do
    s=$(cat "$S/out/status/shard-$i" 2>/dev/null || echo missing)
    [[ $s == 0 || $s == 1 ]] || fail "shard $i: bench exit status $s"
  done
  s=$(cat "$S/out/status/merge" 2>/dev/null || echo missing)
  [[ $s == 0 || $s == 1 ]] || fail "merge: exit status $s ($(job_state "$merge"))"
  [[ -f $S/out/merged/results.csv ]] || fail "no merged results.csv"
  say "bench exit statuses: $(cd "$S/out/status" && grep -H . shard-* merge | tr '\n' ' ')"
}

# The interrupted array: some shard stopped with 143, the merge cancelled, not run.
check_interrupted() {
  grep -qx 143 "$S"/out/status/shard-* ||
    fail "no shard was interrupted (raise the bench's size or lower --interrupt)"
  [[ ! -f $S/out/status/merge ]] || fail "the merge ran after an interrupted shard"
  say "interrupted: shard statuses $(cat "$S"/out/status/shard-* | tr '\n' ' ')," \
    "merge $(job_state "$merge")"
}

compare_tables() {
  local a=$S/local/results.csv b=$S/out/merged/results.csv
  say "merged vs local results.csv ($(($(wc -l <"$a") - 1)) and $(($(wc -l <"$b") - 1)) rows)"
  # --rtol 0: every value equal as text or as a number; both ways, so no row is extra on a side
  local compare=(env PYTHONPATH="$repo/python" python3 -m basereact.reports compare-results)
  if ! "${compare[@]}" "$a" "$b" --rtol 0 || ! "${compare[@]}" "$b" "$a" --rtol 0; then
    fail "the merged results differ from the local bench's"
  fi
  [[ $(wc -l <"$a") == $(wc -l <"$b") ]] || fail "row counts differ"
}

main() {
  local t_all t_cluster cluster_s local_s rc=0
  t_all=$(now)
  install_packages
  # a Slurm environment around us (the script run inside a job) must not steer our cluster
  unset "${!SLURM_@}" "${!SBATCH_@}" "${!SRUN_@}" "${!SALLOC_@}" "${!SQUEUE_@}" "${!SINFO_@}"
  stop_stale
  S=$(mktemp -d "$base/basereact-slurm.XXXXXX")
  trap cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  echo "$$" >"$S/$marker"
  mkdir -p "$S"/{etc,run,log,state,spool,out}
  export SLURM_CONF=$S/etc/slurm.conf
  say "scratch $S; bench: $BASEREACT bench ${bench_args[*]}; $shards shards"
  write_config
  start_daemons

  t_cluster=$(now)
  submit "${time_limit:+--time $time_limit}" "${bench_args[@]}"
  if [[ -n $interrupt || -n $time_limit ]]; then
    if [[ -n $interrupt ]]; then interrupt_array; fi
    wait_jobs "$array,$merge"
    show_outputs
    check_interrupted
    say "resubmitting with --resume"
    submit "" "${bench_args[@]}" --resume
  fi
  wait_jobs "$array,$merge"
  cluster_s=$(since "$t_cluster")
  show_outputs
  check_statuses
  say "array $array and merge $merge done in $cluster_s s (submission to merged tables)"

  local t_local
  t_local=$(now)
  "$BASEREACT" bench "${bench_args[@]}" --out "$S/local" >"$S/log/local-bench.out" || rc=$?
  local_s=$(since "$t_local")
  tail -n 1 "$S/log/local-bench.out"
  [[ $rc == 0 || $rc == 1 ]] || fail "the local bench exited $rc"
  say "local bench done in $local_s s"
  compare_tables
  say "PASSED: the merged results.csv of $shards shards equals the local bench's (timing aside);" \
    "cluster $cluster_s s, local $local_s s, all $(since "$t_all") s"
}

main
