#!/usr/bin/env bash
# The figure pipeline on a Slurm cluster: the runs of a figure go out as one job array
# (sbatch --wait) and the figure is made from what the tasks wrote. Where no controller answers,
# the test starts a one-node cluster of its own on localhost, from Debian's munge and slurm-wlm
# (`make test` installs them): munged, slurmctld and slurmd as root, in a temporary folder and on
# free ports, stopped at the end. Skipped (exit 77) only where that cannot be done (not root, or
# the packages missing).
set -euo pipefail
figure=$1
work=$(mktemp -d)
chmod 755 "$work"  # munged's socket folder must be reachable by every user
cluster=""

daemons=()  # pids: they run in the foreground as this script's children, which it reaps
stop_cluster() {
  [ ${#daemons[@]} -gt 0 ] || return 0
  scontrol shutdown > /dev/null 2>&1 || true
  kill "${daemons[@]}" 2> /dev/null || true
  wait "${daemons[@]}" 2> /dev/null || true
}
trap 'stop_cluster; rm -rf "$work"' EXIT

free_port() {  # a TCP port nothing listens on, not one of those given
  local port
  for port in $(shuf -i 20000-40000 -n 100); do
    case " $* " in *" $port "*) continue ;; esac
    ss -Hltn "sport = :$port" | grep . > /dev/null || { echo "$port"; return 0; }
  done
  return 1
}

start_cluster() {
  cluster="$work/cluster"
  mkdir -p "$cluster/state" "$cluster/spool"
  head -c 128 /dev/urandom > "$cluster/munge.key"
  chmod 600 "$cluster/munge.key"
  munged --foreground --force --socket="$cluster/munge.sock" --key-file="$cluster/munge.key" \
         --pid-file="$cluster/munged.pid" --log-file="$cluster/munged.log" --seed-file="$cluster/munge.seed" &
  daemons+=($!)
  for _ in $(seq 50); do [ -S "$cluster/munge.sock" ] && break; sleep 0.1; done
  local controller_port node_port
  controller_port=$(free_port)
  node_port=$(free_port "$controller_port")
  cat > "$cluster/slurm.conf" <<CONF
ClusterName=granseg-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$controller_port
SlurmdPort=$node_port
AuthType=auth/munge
AuthInfo=socket=$cluster/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=granseg Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$cluster/slurm.conf"
  slurmctld -D -f "$SLURM_CONF" > /dev/null 2>&1 &
  daemons+=($!)
  slurmd -D -f "$SLURM_CONF" -N localhost > /dev/null 2>&1 &
  daemons+=($!)
  for _ in $(seq 100); do
    sinfo -h -o %T 2> /dev/null | grep idle > /dev/null && return 0
    sleep 0.2
  done
  echo "FAIL: the one-node Slurm cluster did not come up"
  tail -n 5 "$cluster"/*.log
  exit 1
}

if ! { command -v squeue > /dev/null && squeue > /dev/null 2>&1; }; then
  for tool in munged slurmctld slurmd sbatch sinfo scontrol ss shuf; do
    command -v "$tool" > /dev/null || { echo "SKIP: no Slurm controller answers, and $tool is not installed"; exit 77; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: no Slurm controller answers, and a cluster of its own needs root"; exit 77; }
  start_cluster
  echo "started a one-node Slurm cluster ($SLURM_CONF)"
fi
"$figure" make fig1 --profile quick --launcher slurm --jobs 2 --cache "$work/cache" --out "$work/out" --no-plot
ls "$work"/cache/*.h5 > /dev/null || { echo "FAIL: the Slurm tasks wrote no run file"; exit 1; }
"$figure" check fig1 --profile quick --out "$work/out"
# A run whose .part and checkpoint cannot be resumed goes out a second time, from the start.
run=$(ls "$work"/cache/*.h5 | head -1)
cp "$run" "$work/first.h5"
rm "$run"
echo "torn" > "$run.part"; echo "torn" > "$run.checkpoint"
"$figure" make fig1 --profile quick --launcher slurm --jobs 2 --cache "$work/cache" --out "$work/out" --no-plot \
  2> "$work/again.log" || { cat "$work/again.log"; echo "FAIL: a run that cannot be resumed failed the make"; exit 1; }
grep -q "failed (.*); running it from the start" "$work/again.log" ||
  { cat "$work/again.log"; echo "FAIL: the failed resume was not run again from the start"; exit 1; }
h5diff -q "$run" "$work/first.h5" /particles /particles || { echo "FAIL: the run from the start differs from the first"; exit 1; }
