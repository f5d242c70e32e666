#!/usr/bin/env bash
# Faults during `cortexfold simulate`: SIGKILL at several points then --resume, and SIGINT
# (final checkpoint, exit 130) then --resume, each give a result bitwise identical to an
# uninterrupted run; an interrupted run leaves no file at --out; bad options exit 2.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SAME="$CORTEXFOLD_SOURCE_DIR/scripts/h5same.py"
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }

MESH="$SCRATCH/ell.mesh"
expect_exit 0 "generate mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.12 --algorithm delaunay -o "$MESH"
BASE=("$CF" simulate "$MESH" --steps 1500 --snapshot-steps 400,1000 --perturb 1.04,0.98 --quiet)
RUN=("${BASE[@]}" --checkpoint-every 100)

expect_exit 0 "uninterrupted run" -- "${RUN[@]}" --out "$SCRATCH/ref.h5"
[ -f "$SCRATCH/ref.h5.ckpt.h5" ] && { echo "FAIL: checkpoint left after a finished run"; fail=1; }

# Bad options.
expect_exit 2 "both --steps and --t-end" -- "$CF" simulate "$MESH" --out "$SCRATCH/x.h5" --steps 10 --t-end 0.1
expect_exit 2 "bad perturbation" -- "$CF" simulate "$MESH" --out "$SCRATCH/x.h5" --steps 10 --perturb 1.0,-2
expect_exit 2 "unknown config key" -- "$CF" simulate "$MESH" --out "$SCRATCH/x.h5" --steps 10 --set model.no_such_key=1
expect_exit 1 "unwritable output" -- "$CF" simulate "$MESH" --out "$SCRATCH/no/such/dir/x.h5" --steps 10

# A time step too large for the mesh: warned up front naming the worst element, then the run
# stops at the blow-up (exit 1) naming the step, the node and dt_factor; no result file.
expect_exit 1 "time step too large" -- "$CF" simulate "$MESH" --out "$SCRATCH/dt.h5" --steps 400 --set mechanics.dt_factor=3
expect_out "exceeds the stable step" "dt warning names the worst element"
expect_out "lower dt_factor" "blow-up says what to change"
[ -e "$SCRATCH/dt.h5" ] && { echo "FAIL: a blown-up run left $SCRATCH/dt.h5"; fail=1; }

# SIGKILL at several points, resume until done.
for delay in 0.3 0.7 1.2; do
  out="$SCRATCH/kill_$delay.h5"
  "${RUN[@]}" --out "$out" & pid=$!
  sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  if [ -f "$out" ]; then
    echo "(run finished before the kill at ${delay}s)"
  else
    tries=0
    while [ ! -f "$out" ] && [ $tries -lt 5 ]; do
      if [ -f "$out.ckpt.h5" ]; then "${RUN[@]}" --out "$out" --resume; else "${RUN[@]}" --out "$out" --fresh; fi
      tries=$((tries + 1))
    done
  fi
  OUT=$($PY "$SAME" "$SCRATCH/ref.h5" "$out" 2>&1); code=$?
  if [ $code -ne 0 ]; then echo "FAIL: SIGKILL at ${delay}s + resume differs: $OUT"; fail=1; else pass_count=$((pass_count + 1)); fi
done

# SIGINT: final checkpoint, exit 130, nothing at --out; then resume.
out="$SCRATCH/int.h5"
"${BASE[@]}" --out "$out" & pid=$!
sleep 0.8; kill -INT "$pid"; wait "$pid"; code=$?
if [ -f "$out" ]; then
  echo "(run finished before SIGINT)"
else
  [ $code -eq 130 ] || { echo "FAIL: SIGINT exit $code, expected 130"; fail=1; }
  [ -f "$out.ckpt.h5" ] || { echo "FAIL: no checkpoint after SIGINT"; fail=1; }
  expect_exit 2 "existing checkpoint needs --resume or --fresh" -- "${RUN[@]}" --out "$out"
  expect_exit 0 "resume after SIGINT" -- "${RUN[@]}" --out "$out" --resume
fi
OUT=$($PY "$SAME" "$SCRATCH/ref.h5" "$out" 2>&1) || { echo "FAIL: SIGINT + resume differs: $OUT"; fail=1; }
finish
