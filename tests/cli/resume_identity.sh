#!/usr/bin/env bash
# A checkpoint records the identity of its run (root attributes run_hash and run_identity:
# mesh content, resolved model, dt, perturbation, steps and snapshots, code version): --resume
# with anything that changes the bits is refused (exit 2) naming the differing keys and leaves
# the checkpoint as it was; the same run resumes, and its result carries the same run hash as an
# uninterrupted run. A checkpoint without an identity, or with an edited one, is refused.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.25 --algorithm delaunay -o ell.mesh
expect_exit 0 "second mesh" -- "$CF" mesh ellipsoid --axes 1,0.75,0.6 --size 0.25 --algorithm delaunay -o ell2.mesh
RUN=(simulate --steps 100000 --snapshot-steps 100 --perturb 1.04,0.98 --checkpoint-every 50 --quiet)

# An interrupted run: SIGINT once the first checkpoint exists (final checkpoint, exit 130).
"$CF" simulate ell.mesh --out r.h5 "${RUN[@]:1}" 2>/dev/null & pid=$!
for _ in $(seq 200); do [ -f r.h5.ckpt.h5 ] && break; sleep 0.05; done
kill -INT "$pid"; wait "$pid"; code=$?
[ $code -eq 130 ] && [ -f r.h5.ckpt.h5 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no interrupted run (exit $code)"; finish; }
cp r.h5.ckpt.h5 ckpt_before.h5

# expect_refused DESC KEY -- ARGS...: exit 2 naming KEY, the checkpoint unchanged, no result.
expect_refused() {
  local desc="$1" key="$2"; shift 3
  expect_exit 2 "$desc" -- "$CF" "$@"
  expect_out "cannot resume: it belongs to another run" "$desc: refused as another run"
  expect_out "$key" "$desc: names $key"
  cmp -s r.h5.ckpt.h5 ckpt_before.h5 && [ ! -e r.h5 ] && pass_count=$((pass_count + 1)) \
    || { echo "FAIL: $desc: the checkpoint changed or a result appeared"; fail=1; }
}
expect_refused "another growth.alpha1" "config.growth.alpha1 (1.829 in the checkpoint, 1.85 in this run)" -- \
  simulate ell.mesh --out r.h5 "${RUN[@]:1}" --resume --set growth.alpha1=1.85
expect_refused "another --steps" "run.steps (100000 in the checkpoint, 90000 in this run)" -- \
  simulate ell.mesh --out r.h5 --steps 90000 --snapshot-steps 100 --perturb 1.04,0.98 --checkpoint-every 50 --quiet --resume
expect_refused "another --snapshot-steps" "run.snapshot_steps (0,100,100000 in the checkpoint, 0,100,200,100000 in this run)" -- \
  simulate ell.mesh --out r.h5 "${RUN[@]:1}" --snapshot-steps 200 --resume
expect_refused "another --perturb" "perturbation.a" -- \
  simulate ell.mesh --out r.h5 --steps 100000 --snapshot-steps 100 --perturb 1.05,0.98 --checkpoint-every 50 --quiet --resume
expect_refused "another mesh" "mesh.nodes" -- simulate ell2.mesh --out r.h5 "${RUN[@]:1}" --resume --checkpoint r.h5.ckpt.h5
expect_refused "another dt" "config.derived.dt" -- simulate ell.mesh --out r.h5 "${RUN[@]:1}" --resume --set mechanics.dt_factor=0.04

# An edited identity, and a checkpoint without one.
cp ckpt_before.h5 edited.ckpt.h5
$PY -c "import h5py; f = h5py.File('edited.ckpt.h5', 'r+'); f.attrs['run_hash'] = '0123456789abcdef'"
expect_exit 1 "edited run_hash" -- "$CF" simulate ell.mesh --out e.h5 "${RUN[@]:1}" --resume --checkpoint edited.ckpt.h5
expect_out "does not match its run_identity" "edit detected"
cp ckpt_before.h5 old.ckpt.h5
$PY -c "import h5py; f = h5py.File('old.ckpt.h5', 'r+'); del f.attrs['run_hash']; del f.attrs['run_identity']"
expect_exit 2 "checkpoint without an identity" -- "$CF" simulate ell.mesh --out o.h5 "${RUN[@]:1}" --resume --checkpoint old.ckpt.h5
expect_out "records no run identity" "missing identity named"

# The same run resumes; its hash is the checkpoint's and an uninterrupted run's. Short runs: the
# resume of a 100000-step run is not waited for, so a shorter interrupted run is resumed instead.
SHORT=(--steps 600 --snapshot-steps 100 --perturb 1.04,0.98 --quiet)
"$CF" simulate ell.mesh --out s.h5 "${SHORT[@]}" --checkpoint-every 50 2>/dev/null & pid=$!
for _ in $(seq 200); do [ -f s.h5.ckpt.h5 ] && break; sleep 0.02; done
kill -INT "$pid" 2>/dev/null; wait "$pid"
if [ -f s.h5.ckpt.h5 ]; then
  expect_exit 0 "resume of the same run" -- "$CF" simulate ell.mesh --out s.h5 "${SHORT[@]}" --checkpoint-every 50 --resume
else
  echo "(the short run finished before SIGINT)"
fi
expect_exit 0 "uninterrupted run" -- "$CF" simulate ell.mesh --out u.h5 "${SHORT[@]}"
$PY - ckpt_before.h5 s.h5 u.h5 <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import sys, json, h5py
c, s, u = (h5py.File(p, "r") for p in sys.argv[1:])
assert s.attrs["run_hash"] == u.attrs["run_hash"], (s.attrs["run_hash"], u.attrs["run_hash"])
assert len(u.attrs["run_hash"]) == 16
ident = json.loads(u.attrs["run_identity"])
assert ident["config.growth.alpha1"] == "1.829" and ident["perturbation.a"] == "1.04", ident
assert ident["run.steps"] == "600" and ident["run.snapshot_steps"] == "0,100,600", ident
ci = json.loads(c.attrs["run_identity"])
assert ci["run.steps"] == "100000" and set(ci) == set(ident), set(ci) ^ set(ident)
PYEOF
# --fresh replaces the other run's checkpoint and claims the new value honestly.
expect_exit 0 "--fresh with the new value" -- "$CF" simulate ell.mesh --out f.h5 --steps 60 --quiet --fresh --set growth.alpha1=1.85
$PY -c "import h5py, json; f = h5py.File('f.h5', 'r'); assert json.loads(f.attrs['run_identity'])['config.growth.alpha1'] == '1.85'" \
  && pass_count=$((pass_count + 1)) || { echo "FAIL: f.h5 identity"; fail=1; }
finish
