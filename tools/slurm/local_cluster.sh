#!/usr/bin/env bash
# A single-node Slurm cluster of its own in DIR (Debian's slurmctld, slurmd
# and munge; as root), for trying the job arrays here and for the test
# tests/integration/test_slurm.sh. Nothing outside DIR is touched: its own
# munge key and socket, state, spool, logs and ports.
#
#   tools/slurm/local_cluster.sh start DIR [PORT]   # prints: export SLURM_CONF=DIR/slurm.conf
#   tools/slurm/local_cluster.sh stop DIR
#
# PORT (default 16817) is slurmctld's; slurmd takes PORT + 1.
set -euo pipefail

cmd=${1:-}; dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR [PORT]" >&2; exit 2; }
port=${3:-16817}

stop() {
  for pid in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  sleep 1
}

start() {
  for exe in munged slurmctld slurmd sbatch; do
    command -v "$exe" >/dev/null || { echo "local_cluster: $exe not found (./daf setup installs slurmctld, slurmd, slurm-client, munge)" >&2; exit 2; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "local_cluster: run as root (slurmd starts jobs as their users)" >&2; exit 2; }
  dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
  mkdir -p "$dir"/{state,spool,log,munge}
  [ -f "$dir/munge.key" ] || { head -c 1024 /dev/urandom >"$dir/munge.key"; chmod 400 "$dir/munge.key"; }
  munged --force --key-file="$dir/munge.key" --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed"
  local host cpus mem
  host=$(hostname -s); cpus=$(nproc); mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
  cat >"$dir/slurm.conf" <<CONF
ClusterName=daf
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld
  slurmd
  for _ in $(seq 1 60); do
    sinfo -h -o %T 2>/dev/null | grep -q idle && { echo "export SLURM_CONF=$dir/slurm.conf"; return; }
    sleep 0.5
  done
  echo "local_cluster: the node did not come up in 30 s; logs in $dir/log" >&2
  stop
  exit 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR [PORT]" >&2; exit 2 ;;
esac
