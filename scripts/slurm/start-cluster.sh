#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine, for tests and for trying vodoe's sweep job
# array without a real cluster: its own munged (a fresh key, its own socket), slurmctld and slurmd
# as root with proctrack/linuxproc, task/none and no cgroups, on free ports, with every state,
# spool, log and pid file in STATE_DIR. Nothing outside STATE_DIR is touched and no system
# service is used, so it runs beside a machine's own Slurm or munge, and several at once.
#
#   scripts/slurm/start-cluster.sh [STATE_DIR]   # default: a new /tmp/vodoe-slurm.XXXXXX
#   source STATE_DIR/env.sh                      # SLURM_CONF for sbatch, squeue, scontrol
#   sbatch --wait --array=1-4 scripts/slurm/sweep.sbatch my.yaml runs/my
#   scripts/slurm/stop-cluster.sh STATE_DIR
#
# Prints STATE_DIR on standard output once the node is idle (ready for jobs). When a daemon
# cannot start, prints one line on standard error saying which and why (from its log) and exits 1,
# after stopping what it started. Needs root (slurmd runs jobs as their users) and the Debian
# packages slurm-wlm and munge (scripts/install-deps.sh installs them).
set -euo pipefail

state=""
fail() { echo "start-cluster.sh: $*" >&2; "$(dirname "$0")/stop-cluster.sh" "$state" >/dev/null 2>&1 || true; exit 1; }
# The last error-like line of a log file, for the one-line reason.
reason() { [ -f "$1" ] && { grep -iE "error|fatal|cannot|failed|unable" "$1" | tail -n 1 || tail -n 1 "$1"; } | tr -s ' ' | cut -c1-300; }

[ "$(id -u)" -eq 0 ] || { echo "start-cluster.sh: must run as root (slurmd runs the jobs as their users)" >&2; exit 1; }
for tool in munged slurmctld slurmd scontrol sinfo python3; do
  command -v "$tool" >/dev/null || { echo "start-cluster.sh: '$tool' is not installed (scripts/install-deps.sh installs slurm-wlm and munge)" >&2; exit 1; }
done
getent passwd munge >/dev/null || { echo "start-cluster.sh: there is no user 'munge' (install the munge package)" >&2; exit 1; }
state=${1:-}
if [ -z "$state" ]; then state=$(mktemp -d /tmp/vodoe-slurm.XXXXXX); fi
mkdir -p "$state"
state=$(cd "$state" && pwd)

# munged refuses keys that others can read and socket folders that others can write: its own folder.
chmod 755 "$state"
mkdir -p "$state/munge" "$state/slurm/state" "$state/slurm/spool"
chown munge: "$state/munge"
chmod 755 "$state/munge"  # the socket folder must be searchable by every client
dd if=/dev/urandom of="$state/munge/munge.key" bs=1 count=1024 status=none
chown munge: "$state/munge/munge.key"
chmod 400 "$state/munge/munge.key"
socket="$state/munge/munge.socket"
runuser -u munge -- munged --socket="$socket" --key-file="$state/munge/munge.key" \
  --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" \
  --seed-file="$state/munge/munged.seed" >"$state/munge/start.log" 2>&1 ||
  fail "munged did not start: $(reason "$state/munge/start.log") $(reason "$state/munge/munged.log")"
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || fail "munged started but its socket $socket did not appear: $(reason "$state/munge/munged.log")"

# Two free TCP ports (the kernel's choice for port 0, released again just before slurmctld binds).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
cpus=$(nproc)
# 90 % of the memory, in MB: a node configured with more than it has is drained as "Low RealMemory".
memory=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
conf="$state/slurm.conf"
cat >"$conf" <<CONF
# One-node cluster of scripts/slurm/start-cluster.sh (state in $state).
ClusterName=vodoe
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$state/slurm/state
SlurmdSpoolDir=$state/slurm/spool
SlurmctldPidFile=$state/slurm/slurmctld.pid
SlurmdPidFile=$state/slurm/slurmd.pid
SlurmctldLogFile=$state/slurm/slurmctld.log
SlurmdLogFile=$state/slurm/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=300
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
echo "export SLURM_CONF='$conf'" >"$state/env.sh"
export SLURM_CONF="$conf"

slurmctld -f "$conf" >"$state/slurm/slurmctld.start.log" 2>&1 ||
  fail "slurmctld did not start: $(reason "$state/slurm/slurmctld.start.log") $(reason "$state/slurm/slurmctld.log")"
slurmd -f "$conf" >"$state/slurm/slurmd.start.log" 2>&1 ||
  fail "slurmd did not start: $(reason "$state/slurm/slurmd.start.log") $(reason "$state/slurm/slurmd.log")"

# Ready when the node is idle (slurmd registered with slurmctld); 30 s at most.
node_state=""
for _ in $(seq 150); do
  node_state=$(sinfo -h -n "$host" -o %T 2>/dev/null | head -n 1 || true)
  case "$node_state" in idle*) break ;; esac
  sleep 0.2
done
case "$node_state" in
  idle*) ;;
  *) fail "the node $host did not become idle within 30 s (state '${node_state:-none}'): slurmctld: $(reason "$state/slurm/slurmctld.log"); slurmd: $(reason "$state/slurm/slurmd.log")" ;;
esac
echo "$state"
