#!/usr/bin/env bash
# Stops the one-node cluster of scripts/slurm/start-cluster.sh STATE_DIR: `scontrol shutdown`
# for slurmctld and slurmd, then munged by its pid file; each daemon still alive after 10 s is
# ended by its pid file (only the processes the cluster started). Leaves STATE_DIR (logs) in place.
#   scripts/slurm/stop-cluster.sh STATE_DIR
set -uo pipefail
state=${1:?usage: stop-cluster.sh STATE_DIR}
[ -d "$state" ] || exit 0
alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
stop_pid_file() {
  local file=$1
  alive "$file" || return 0
  kill -TERM "$(cat "$file")" 2>/dev/null
  for _ in $(seq 50); do alive "$file" || return 0; sleep 0.2; done
  kill -KILL "$(cat "$file")" 2>/dev/null || true
}
if [ -f "$state/slurm.conf" ]; then
  SLURM_CONF="$state/slurm.conf" timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  for _ in $(seq 50); do
    alive "$state/slurm/slurmctld.pid" || alive "$state/slurm/slurmd.pid" || break
    sleep 0.2
  done
fi
stop_pid_file "$state/slurm/slurmd.pid"
stop_pid_file "$state/slurm/slurmctld.pid"
stop_pid_file "$state/munge/munged.pid"
exit 0
