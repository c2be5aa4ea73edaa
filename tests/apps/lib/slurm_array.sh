#!/usr/bin/env bash
# CTest cli.slurm_array: the sample study as a real Slurm job array. It starts a single-node Slurm from Debian's
# packages (munged on a private socket, slurmctld and slurmd on localhost on free ports, everything in its own
# folders), submits scripts/slurm/reckon-batch.sbatch as an array of 3 shards and the merge as a job that depends
# on it (docs/batch.md's recipe), and checks that the merged outputs equal a single-process `reckon batch` byte for
# byte, run records aside (the comparison of tests/apps/lib/batch.cmake). Every daemon it started is stopped on
# exit, whatever happened.
#
#   slurm_array.sh RECKON SOURCE_DIR TMP CMAKE
#
# Exit status 77 (the test's SKIP_RETURN_CODE) with the missing package named where Slurm or MUNGE is not
# installed; 1 on any failure, with the daemons' logs. It needs no root: the daemons run as the user who runs it
# (SlurmUser, SlurmdUser), who is then the only one whose jobs they can start (unless that user is root).
set -euo pipefail
# Absolute paths: the jobs run in another folder (--chdir).
reckon=$(realpath "$1") src=$(realpath "$2") tmp=$(realpath -m "$3") cmake=$4
PATH=$PATH:/usr/sbin:/sbin
# Bounds on every wait, s: a daemon's start, the node becoming idle, and the whole array with its merge.
start_s=20 idle_s=30 array_s=120

skip() {
  echo "SKIPPED: $*"
  exit 77
}
for pair in munged:munge mungekey:munge slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client \
            sinfo:slurm-client scontrol:slurm-client scancel:slurm-client; do
  command -v "${pair%%:*}" > /dev/null ||
    skip "${pair%%:*} not found: install Debian's ${pair#*:} (scripts/install-deps.sh installs slurm-wlm and munge)"
done
user=$(id -un)

rm -rf "$tmp"
mkdir -p "$tmp/logs" "$tmp/state"
# A Unix socket path may not exceed 107 bytes, and the build folder can be deep: MUNGE's socket and slurmd's spool
# (where each job step has one) live in a short folder of their own. munged wants its socket's folder open to all
# (0755): clients of every user must reach it.
run_dir=$(mktemp -d "${TMPDIR:-/tmp}/reckon-slurm.XXXXXX")
chmod 755 "$run_dir"
mkdir "$run_dir/spool"
pids=()

stop_all() {
  local rc=$?
  if [ -f "$tmp/slurm.conf" ] && [ ${#pids[@]} -ge 2 ]; then
    scancel --quiet --full --user="$user" 2> /dev/null || true
    for _ in $(seq 20); do  # Jobs are ended by slurmd, so it must outlive them.
      [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
      sleep 0.5
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[i]}" 2> /dev/null || true
    wait "${pids[i]}" 2> /dev/null || true
  done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    # *.out is what a daemon printed before its log file was open (and a copy of the rest, without times).
    for log in "$tmp"/logs/*.log "$tmp"/logs/*.out; do
      [ -f "$log" ] && { echo "==== $log"; tail -n "$([[ $log == *.out ]] && echo 5 || echo 40)" "$log"; }
    done
  fi
  rm -rf "$run_dir"
  exit "$rc"
}
trap stop_all EXIT
trap 'exit 143' TERM INT HUP  # A signal becomes an exit, so that stop_all runs.
# daemon <command...>: starts a daemon in the background that receives SIGTERM if this script dies without running
# stop_all (CTest kills a test that overruns its TIMEOUT with SIGKILL).
daemon() {
  setpriv --pdeathsig TERM "$@" &
  pids+=($!)
}

fail() {
  echo "FAILED: $*" >&2
  exit 1
}
# finished <job>: the job has ended, one way or another (it is still listed: MinJobAge keeps it for 300 s).
# Not a pipe into `grep -q`: under pipefail, scontrol killed by SIGPIPE would fail the pipe and end the wait early.
finished() {
  local state
  state=$(scontrol -o show job "$1") || return 1
  [[ ! "$state" =~ JobState=(PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED) ]]
}
# wait_for <seconds> <what> <command...>: polls the command every 0.2 s until it succeeds, or fails naming <what>
# when the time is up or as soon as a daemon started here has died.
wait_for() {
  local bound=$1 what=$2 pid
  shift 2
  local deadline=$((SECONDS + bound))
  until "$@" > /dev/null 2>&1; do
    for pid in "${pids[@]}"; do
      kill -0 "$pid" 2> /dev/null || fail "$what: process $pid ended (logs below)"
    done
    [ "$SECONDS" -lt "$deadline" ] || fail "$what after ${bound} s (logs below)"
    sleep 0.2
  done
}

# MUNGE, which authenticates every Slurm message: a fresh key, a private socket.
mungekey --create --keyfile="$run_dir/munge.key"
daemon munged --foreground --socket="$run_dir/munge.sock" --key-file="$run_dir/munge.key" \
  --pid-file="$run_dir/munged.pid" --log-file="$tmp/logs/munged.log" --seed-file="$run_dir/munged.seed" \
  > "$tmp/logs/munged.out" 2>&1
wait_for "$start_s" "munged did not answer on $run_dir/munge.sock" \
  bash -c "munge -n -S '$run_dir/munge.sock' | unmunge -S '$run_dir/munge.sock'"

# Two free TCP ports, so that nothing else on the machine (another Slurm, another run of this test) is in the way.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks: s.bind(("", 0))
print(*[s.getsockname()[1] for s in socks])')
node=$(hostname -s)
cat > "$tmp/slurm.conf" << EOF
# One node on localhost for tests/apps/lib/slurm_array.sh: no cgroups, no accounting, no file outside its folders.
ClusterName=reckon-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$run_dir/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$run_dir/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/logs/slurmctld.log
SlurmdLogFile=$tmp/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

daemon slurmctld -D > "$tmp/logs/slurmctld.out" 2>&1
wait_for "$start_s" "slurmctld did not answer on port $ctld_port" scontrol ping
daemon slurmd -D -N "$node" > "$tmp/logs/slurmd.out" 2>&1
wait_for "$idle_s" "node $node did not become idle" bash -c "sinfo -h -n '$node' -o %t | grep -qx idle"

study=$src/data/sample/study.toml
options="--fixes-per-hour 12"
began=$SECONDS
# shellcheck disable=SC2086  # $options is a list of words.
"$reckon" batch "$study" --method dcdr --threads 1 $options --out "$tmp/single" > "$tmp/logs/single.log" 2>&1 ||
  fail "single-process reckon batch (see $tmp/logs/single.log)"
single_s=$((SECONDS - began))

began=$SECONDS
array=$(RECKON=$reckon RECKON_STUDY=$study RECKON_OUT=$tmp/array RECKON_SHARDS=3 RECKON_METHODS=dcdr \
        RECKON_OPTIONS=$options sbatch --parsable --array=0-2 --cpus-per-task=1 --chdir="$tmp" \
        --output="$tmp/logs/shard-%a.log" "$src/scripts/slurm/reckon-batch.sbatch")
# Polled here rather than `sbatch --wait`, whose own polling backs off to tens of seconds between looks. The array
# first: a failed task leaves the merge pending for ever (its dependency can never be met).
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$tmp" --output="$tmp/logs/merge.log" \
        --job-name=reckon-merge --wrap="exec '$reckon' batch --merge '$tmp/array' --out '$tmp/array'")
deadline=$((SECONDS + array_s))
wait_for "$array_s" "the job array $array did not finish" finished "$array"
for k in 0 1 2; do
  state=$(scontrol -o show job "${array}_$k")
  [[ "$state" == *"JobState=COMPLETED"* && "$state" == *"ExitCode=0:0"* ]] ||
    fail "array task $k did not complete (see $tmp/logs/shard-$k.log): $state"
  grep -q "2 of 6 deployment(s) (shard $k/3)" "$tmp/logs/shard-$k.log" ||
    fail "array task $k did not run shard $k/3 (see $tmp/logs/shard-$k.log)"
done
wait_for $((deadline - SECONDS)) "the merge job $merge did not finish" finished "$merge"
slurm_s=$((SECONDS - began))
state=$(scontrol -o show job "$merge")
[[ "$state" == *"JobState=COMPLETED"* && "$state" == *"ExitCode=0:0"* ]] || fail "the merge job: $state"
grep -q "6 ok" "$tmp/logs/merge.log" || fail "the merged table does not hold 6 ok runs (see $tmp/logs/merge.log)"
rm -f "$tmp"/array/summary.shard-* "$tmp"/array/batch.shard-*
"$cmake" -DA="$tmp/single" -DB="$tmp/array" -DWHAT="3 Slurm array tasks, merged" -DTMP="$tmp/cmake" \
  -P "$src/tests/apps/lib/same_outputs.cmake" || fail "the merged outputs differ from the single-process batch"
echo "single process ${single_s} s; Slurm array of 3 shards and the merge ${slurm_s} s; outputs identical"
