#!/usr/bin/env bash
# Stops the test cluster started by start-slurm.sh (state folder $1).
STATE="${1:-/tmp/cf-slurm}"
for f in slurmd slurmctld; do
  [ -f "$STATE/$f.pid" ] && kill "$(cat "$STATE/$f.pid")" 2>/dev/null
done
sleep 1
exit 0
