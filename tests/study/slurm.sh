#!/usr/bin/env bash
# The study as a Slurm job array on a real single-node cluster on this machine: munged,
# slurmctld and slurmd started here (as root) with a generated slurm.conf in a scratch folder,
# tests/study/small.ini submitted through scripts/study.sbatch as a 3-task array, the shards
# merged and compared with the local run. A failure means a study does not run the same on
# Slurm (--shard slurm, the sbatch script, merge). Where Slurm cannot start (not root, the
# packages missing, the daemons refusing) it exits 77, which ctest reports as skipped, never
# as passed. Every daemon it started is stopped on every way out (trap). It prints how long
# it took, and each stage, on every way out (a line "timing: study_slurm ...", which .ci/run
# shows). On a loaded machine the waits are long (the daemons' start, the array), each
# bounded so that the whole stays inside the ctest TIMEOUT (600 s).
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
small="$here/small.ini"
sbatch_script="$here/../../scripts/study.sbatch"
work=$(mktemp -d)
chmod 755 "$work"
pids=()
t_start=$SECONDS
stages=""
stage() { stages="$stages, $1 $(( SECONDS - t_mark )) s"; t_mark=$SECONDS; }
t_mark=$SECONDS
timing() { echo "timing: study_slurm $1 in $(( SECONDS - t_start )) s${stages}"; }
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
skip() { timing skipped; echo "SKIPPED: $*"; for f in "$work"/*.log; do [ -s "$f" ] && { echo "--- $f"; tail -5 "$f"; }; done; exit 77; }
fail() { timing failed; echo "FAIL: $*" >&2; for f in "$work"/*.log; do [ -s "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "not root (the daemons run as root here)"
for c in munged slurmctld slurmd sbatch sinfo python3; do
  command -v $c >/dev/null || skip "$c not installed (scripts/install-deps.sh installs it)"
done

# munge with a key and socket of its own (another run of this test may be going on)
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$work/munge.key"
munged --force --socket="$work/munge.sock" --key-file="$work/munge.key" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge.seed" \
  || skip "munged did not start"
for _ in $(seq 1 50); do [ -s "$work/munged.pid" ] && break; sleep 0.1; done
[ -s "$work/munged.pid" ] && pids+=("$(cat "$work/munged.pid")") || skip "munged wrote no pid"

# free ports for the controller and the node daemon
read -r p1 p2 < <(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1", 0)) for x in s]
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=mltest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$p1
SlurmdPort=$p2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out.log" 2>&1 &
pids+=($!)
# the node comes up within 150 s (the daemons start slowly on a loaded machine; a daemon that
# died meanwhile ends the wait at once)
up=0
for _ in $(seq 1 300); do
  state=$(sinfo -h -n "$node" -o %t 2>/dev/null)
  case "$state" in idle*) up=1; break ;; esac
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || skip "a Slurm daemon exited (its log below)"; done
  sleep 0.5
done
[ $up -eq 1 ] || skip "the single-node cluster did not come up in 150 s (node state '${state:-none}')"
stage "cluster up"

# the local run: the reference
"$bin" study "$small" --out "$work/local" --quiet || fail "local run"
stage "local run"
# the array: 3 tasks, one CPU each, waited for (at most 300 s: a few seconds unloaded)
cd "$work"
MICROLIFT="$bin" timeout 300 sbatch --wait --array=0-2 --cpus-per-task=1 \
  --output="$work/task-%a.log" "$sbatch_script" "$small" "$work/slurm" >"$work/sbatch.log" 2>&1 \
  || fail "sbatch --wait: $(cat "$work/sbatch.log")"
stage "3-task array"
for k in 0 1 2; do
  [ -f "$work/slurm/shard-$k/results.csv" ] || fail "task $k wrote no results: $(cat "$work/task-$k.log" 2>/dev/null)"
done
"$bin" study merge "$work"/slurm/shard-0 "$work"/slurm/shard-1 "$work"/slurm/shard-2 \
  --out "$work/merged" >"$work/merge.log" 2>&1 || fail "merge: $(cat "$work/merge.log")"
strip() { awk 'NR <= 2 { print; next } { sub(/,[^,]*$/, ""); print }' "$1"; }
diff <(strip "$work/local/results.csv") <(strip "$work/merged/results.csv") \
  || fail "the array's merged results differ from the local run"
stage "merge"
timing passed
exit 0
