#!/usr/bin/env bash
# The Slurm test: brings up a throwaway single-node Slurm (Debian's munge, slurmctld, slurmd,
# slurm-client; no systemd, as root), runs a shipped study as a 4-task job array with
# `ridestudy slurm --submit`, checks it with `ridestudy status` and against a single-process
# run point by point, then kills a task of a larger array part-way with SIGKILL, runs that task
# again and checks that the dataset is still exact, then runs a study split into two arrays by
# --max-array-size. Every job is cancelled and every daemon it
# started is stopped by its PID, whatever happens.
#
# usage: tests/slurm/run.sh PATH/TO/ridestudy
set -euo pipefail
BIN=$(readlink -f "${1:?usage: tests/slurm/run.sh PATH/TO/ridestudy}")
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(mktemp -d /tmp/ridestudy-slurm.XXXXXX)
mkdir -p "$W"/{state,spool,log,out}
export SLURM_CONF=$W/slurm.conf
PIDS=()

say() { printf '[slurm-test] %s\n' "$*"; }

teardown() {
  local rc=$?
  if [ -s "$SLURM_CONF" ] && command -v scancel >/dev/null; then
    # slurmstepd outlives slurmd: cancel the jobs before stopping the daemons
    timeout 15 scancel --user=root 2>/dev/null || true
    timeout 30 bash -c 'while squeue -h 2>/dev/null | grep -q .; do sleep 0.5; done' || true
  fi
  for p in "${PIDS[@]}"; do
    { kill "$p" && wait "$p"; } 2>/dev/null || true
    say "stopped pid $p"
  done
  if [ "$rc" -ne 0 ]; then
    say "FAILED (exit $rc); daemon logs:"
    tail -n 20 "$W"/log/*.log 2>/dev/null || true
  fi
  rm -rf "$W"
  exit "$rc"
}
trap teardown EXIT

install_slurm() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null && command -v sbatch >/dev/null; then
    return
  fi
  say "installing munge and Slurm from Debian's packages"
  apt-get update -q >"$W/log/apt-update.log" 2>&1
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    munge slurmctld slurmd slurm-client >"$W/log/apt.log" 2>&1
}

start_munge() {
  [ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  install -d -o munge -g munge -m 0755 /run/munge   # systemd would create it
  # setpriv, not su: $! must be munged's own PID so that teardown stops it
  setpriv --reuid=munge --regid=munge --clear-groups /usr/sbin/munged -F >"$W/log/munged.log" 2>&1 &
  PIDS=($! "${PIDS[@]}")
  timeout 10 bash -c 'until munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; do sleep 0.1; done'
}

start_slurm() {
  cat >"$SLURM_CONF" <<CONF
ClusterName=ridestudy-ci
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MailProg=/bin/true
MpiDefault=none
NodeName=cinode NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=debug Nodes=cinode Default=YES MaxTime=INFINITE State=UP
CONF
  /usr/sbin/slurmctld -D >"$W/log/slurmctld.log" 2>&1 &
  PIDS=($! "${PIDS[@]}")
  /usr/sbin/slurmd -D -N cinode >"$W/log/slurmd.log" 2>&1 &
  PIDS=($! "${PIDS[@]}")
  timeout 60 bash -c 'until [ "$(sinfo -h -N -o %t 2>/dev/null)" = idle ]; do sleep 0.5; done'
  sinfo
}

# Submits with `ridestudy slurm --submit`, prints the job ids (one per array).
submit() {
  "$BIN" slurm "$@" --submit | tee "$W/log/submit.txt" >&2
  sed -n 's/^submitted job array \([0-9]*\).*/\1/p' "$W/log/submit.txt"
}

wait_job() {
  timeout 600 bash -c "while squeue -h -j $1 2>/dev/null | grep -q .; do sleep 1; done"
}

install_slurm
start_munge
start_slurm
cd "$W"

say "1. damper-map as a 4-task array"
job=$(submit "$REPO/studies/damper-map.toml" --tasks 4 --out "$W/out/array")
wait_job "$job"
cat "$W"/out/array/damper-map/slurm/logs/*.log | grep -v '^damper-map: .*%' | tail -n 8 || true
"$BIN" status "$W/out/array/damper-map"
"$BIN" run "$REPO/studies/damper-map.toml" --out "$W/out/single" -q >/dev/null
python3 "$REPO/tests/python/compare_tables.py" "$W/out/array/damper-map/results" "$W/out/single/damper-map/results"

say "2. a task killed part-way, then run again"
sed -e 's/name = "damper-map"/name = "damper-map-large"/' \
    -e 's/c = { logspace = \[500.0, 30000.0, 61\] }/c = { logspace = [500.0, 30000.0, 1601] }/' \
    "$REPO/studies/damper-map.toml" >"$W/large.toml"
job=$(submit "$W/large.toml" --tasks 4 --out "$W/out/killed")
results="$W/out/killed/damper-map-large/results"
# wait until task 1 has written a part of its own (parts j with j mod 4 = 1), then kill it
timeout 300 bash -c "until ls '$results' 2>/dev/null | grep -Eq 'part-[0-9]*(1|5|9)\.parquet'; do sleep 0.2; done"
scancel --signal=KILL --batch "${job}_1" || scancel --signal=KILL "${job}_1"
wait_job "$job"
if "$BIN" status "$W/out/killed/damper-map-large"; then
  say "expected an incomplete dataset after the kill"; exit 1
fi
"$BIN" slurm "$W/large.toml" --tasks 4 --out "$W/out/killed" >/dev/null
rerun=$(sbatch --parsable --array=1 "$W/out/killed/damper-map-large/slurm/damper-map-large.sbatch" | cut -d';' -f1)
wait_job "$rerun"
"$BIN" status "$W/out/killed/damper-map-large"
"$BIN" run "$W/large.toml" --out "$W/out/single" -q >/dev/null
python3 "$REPO/tests/python/compare_tables.py" "$results" "$W/out/single/damper-map-large/results"

say "3. more tasks than MaxArraySize: split into arrays that together run every shard"
jobs=$(submit "$W/large.toml" --tasks 4 --max-array-size 3 --throttle 2 --out "$W/out/split")
[ "$(echo "$jobs" | wc -l)" -eq 2 ] || { say "expected two job arrays, got: $jobs"; exit 1; }
grep -q -- '--array=0-2%2' "$W/out/split/damper-map-large/slurm/damper-map-large-0.sbatch"
grep -q -- '--array=0-0%2' "$W/out/split/damper-map-large/slurm/damper-map-large-1.sbatch"
for j in $jobs; do wait_job "$j"; done
"$BIN" status "$W/out/split/damper-map-large"
python3 "$REPO/tests/python/compare_tables.py" "$W/out/split/damper-map-large/results" "$W/out/single/damper-map-large/results"
say "passed"
