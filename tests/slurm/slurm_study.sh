#!/usr/bin/env bash
# The Slurm path for real: a one-machine Slurm cluster (tests/slurm/start-slurm.sh), the job
# array + dependent merge job that `cortexfold study --slurm` writes, submitted with its
# submit.sh; the merged summary must equal a one-process study's. The scripts carry the
# --slurm-* options (partition, time, memory, CPUs, extra lines; account and QoS in a script
# that is only written, as this cluster has no accounting) and, without them, a time limit and
# memory computed from the run's estimate. Skips (77) unless run as root with slurm-wlm and
# munge installed.
set -u
CF="$1"
HERE="$(cd "$(dirname "$0")" && pwd)"
SRC="${CORTEXFOLD_SOURCE_DIR:-$HERE/../..}"
CFG="$SRC/tests/data/studies/tiny.toml"
PY=/usr/bin/python3
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root to start slurmctld/slurmd"; exit 77; }
command -v slurmctld >/dev/null && command -v munged >/dev/null || { echo "SKIP: slurm-wlm/munge not installed"; exit 77; }
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
W="${CORTEXFOLD_BINARY_DIR:-/tmp}/test-scratch/slurm"
rm -rf "$W"; mkdir -p "$W"; cd "$W"
STATE="$W/cluster"
export SLURM_CONF
SLURM_CONF=$(bash "$HERE/start-slurm.sh" "$STATE") || { echo "FAIL: could not start slurm"; exit 1; }
trap 'bash "$HERE/stop-slurm.sh" "$STATE"' EXIT
fail=0
"$CF" study "$CFG" --out one --quiet --no-figures || { echo "FAIL: one-process study"; exit 1; }
"$CF" study "$CFG" --out array --slurm --slurm-partition test --slurm-time 00:45:00 --slurm-mem 1500M \
  --slurm-cpus-per-task 1 --slurm-extra=--comment=cortexfold-test || { echo "FAIL: --slurm"; exit 1; }
for f in members.sbatch merge.sbatch submit.sh; do [ -x "array/slurm/$f" ] || { echo "FAIL: array/slurm/$f missing"; fail=1; }; done
grep -q -- "--array=0-8" array/slurm/members.sbatch || { echo "FAIL: array size"; fail=1; }
for line in "--partition=test" "--time=00:45:00" "--mem=1500M" "--cpus-per-task=1" "--comment=cortexfold-test"; do
  for f in members merge; do
    grep -qx -- "#SBATCH $line" "array/slurm/$f.sbatch" || { echo "FAIL: $f.sbatch lacks #SBATCH $line"; fail=1; }
  done
done
# Defaults from the estimate (no 24 h, a memory request), account and QoS from the options.
"$CF" study "$CFG" --out written --slurm --slurm-account lab --slurm-qos short -q || { echo "FAIL: --slurm defaults"; fail=1; }
grep -qx -- "#SBATCH --account=lab" written/slurm/members.sbatch || { echo "FAIL: account"; fail=1; }
grep -qx -- "#SBATCH --qos=short" written/slurm/members.sbatch || { echo "FAIL: qos"; fail=1; }
grep -qE -- "^#SBATCH --time=00:(15|30):00$" written/slurm/members.sbatch || { echo "FAIL: estimated time"; grep time written/slurm/members.sbatch; fail=1; }
grep -qE -- "^#SBATCH --mem=[0-9]+M$" written/slurm/members.sbatch || { echo "FAIL: estimated memory"; fail=1; }
bash array/slurm/submit.sh || { echo "FAIL: submit"; exit 1; }
for _ in $(seq 1 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h)" ] || { echo "FAIL: jobs still queued after 600 s"; squeue; fail=1; }
[ -f array/summary.h5 ] || { echo "FAIL: no merged summary; logs:"; tail -n 5 array/slurm/logs/*.log; exit 1; }
$PY "$SRC/scripts/h5same.py" one/summary.h5 array/summary.h5 --group /corr --group /frob --group /gi --group /status \
  || { echo "FAIL: Slurm summary differs from the one-process study"; fail=1; }
ls array/slurm/logs/member_*.log | wc -l | grep -qx 9 || { echo "FAIL: expected 9 member logs"; fail=1; }
[ $fail -eq 0 ] && echo "slurm study: 9 array tasks + merge job, summary identical to a one-process study"
exit $fail
