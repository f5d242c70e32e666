#!/usr/bin/env bash
# The study end to end on a tiny config: summary facts, figures, --member + --merge equal to a
# one-process study, SIGKILL at several points + rerun equal to an uninterrupted study, bad
# configs rejected naming the key.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SAME="$CORTEXFOLD_SOURCE_DIR/scripts/h5same.py"
CFG="$CORTEXFOLD_SOURCE_DIR/tests/data/studies/tiny.toml"
$PY -c "import h5py, matplotlib" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/matplotlib"; exit 77; }
cd "$SCRATCH"
CMP=(--group /corr --group /corr_reverse --group /frob --group /gi --group /status --group /selection --group /grid --group /steps)

expect_exit 0 "one-process study" -- "$CF" study "$CFG" --out one --quiet --jobs 1
$PY - one/summary.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["complete"] == 1
a, b, steps = f["grid/a"][()], f["grid/b"][()], f["steps"][()]
assert list(a) == [0.9, 1.0, 1.1] and list(b) == [0.9, 1.0, 1.1], (a, b)
assert list(steps) == [0, 100, 200, 400], steps
for tex in ("A1", "A2"):
    for w in ("plain", "area"):
        C = f[f"corr/{tex}/{w}"][()]
        assert C.shape == (4, 3, 3), C.shape
        # the reference with itself: 1 up to the resampling's rounding (identity to 1e-14)
        assert np.all(np.abs(C[:, 1, 1] - 1.0) < 1e-12), ("reference with itself", tex, w, C[:, 1, 1] - 1)
        assert np.all(np.isfinite(C)) and np.all(C <= 1.0) and np.all(C > 0.5), C
    assert np.all(f[f"status/{tex}"][()] == 0)
F = f["frob"][()]
assert F.shape == (4, 3, 3) and np.all(F[:, 1, 1] == 0.0), F[:, 1, 1]
assert np.all(F[0] < 1e-12), F[0]          # M(0) is the fit at step 0 itself
assert f["gi"][()].shape == (4, 3, 3)
print("summary facts ok")
PYEOF
for png in corr_A1_plain corr_A2_plain corr_A1_area frob folded_surfaces eigenfunctions; do
  p="one/figures/$png.png"
  if [ ! -s "$p" ] || [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
    echo "FAIL: $p missing or not a PNG"; fail=1
  else pass_count=$((pass_count + 1)); fi
done

# --member K for every member, then --merge: the same summary.
for k in 0 1 2 3 4 5 6 7 8; do
  expect_exit 0 "member $k" -- "$CF" study "$CFG" --out split --member "$k" --quiet
done
expect_exit 1 "merge before all members (missing one)" -- "$CF" study "$CFG" --out partial --merge --quiet
expect_exit 0 "merge" -- "$CF" study "$CFG" --out split --merge --quiet --no-figures
OUT=$($PY "$SAME" one/summary.h5 split/summary.h5 "${CMP[@]}" 2>&1) || { echo "FAIL: --member/--merge differs: $OUT"; fail=1; }

# Members as 2 concurrent processes (--jobs 2; also the default with OMP_NUM_THREADS=2): the same summary.
expect_exit 0 "study with --jobs 2" -- "$CF" study "$CFG" --out jobs2 --quiet --no-figures --jobs 2
OUT=$($PY "$SAME" one/summary.h5 jobs2/summary.h5 "${CMP[@]}" 2>&1) || { echo "FAIL: --jobs 2 differs: $OUT"; fail=1; }

# SIGINT to a study running member processes: forwarded once, the members checkpoint, exit 130,
# no member process left; the rerun completes with the same summary.
mkdir -p intr && cp one/reference.mesh intr/
"$CF" study "$CFG" --out intr --quiet --no-figures --jobs 2 & pid=$!
sleep 2; kill -INT "$pid"; wait "$pid"; code=$?
if [ "$code" = 130 ] || [ "$code" = 0 ]; then pass_count=$((pass_count + 1)); else echo "FAIL: SIGINT gave exit $code (want 130)"; fail=1; fi
sleep 0.5
if pgrep -f -- "/intr --quiet --no-figures --member" >/dev/null; then echo "FAIL: member processes left after SIGINT"; fail=1; fi
expect_exit 0 "rerun after SIGINT" -- "$CF" study "$CFG" --out intr --quiet --no-figures --jobs 2
OUT=$($PY "$SAME" one/summary.h5 intr/summary.h5 "${CMP[@]}" 2>&1) || { echo "FAIL: SIGINT + rerun differs: $OUT"; fail=1; }

# SIGKILL at several points (the parent of the member processes: they stop with it and
# checkpoint), rerun until done: the same summary.
mkdir -p killed && cp one/reference.mesh killed/   # same mesh file (as a rerun would have)
for delay in 1.5 3 5; do
  "$CF" study "$CFG" --out killed --quiet --no-figures & pid=$!
  sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
done
expect_exit 0 "rerun after kills" -- "$CF" study "$CFG" --out killed --quiet --no-figures
OUT=$($PY "$SAME" one/summary.h5 killed/summary.h5 "${CMP[@]}" 2>&1) || { echo "FAIL: killed + rerun differs: $OUT"; fail=1; }
ls killed/members/*.tmp-* 2>/dev/null && { echo "FAIL: temporary files left after the rerun"; fail=1; }

# Bad configs.
printf '[grid]\na = [0.9, 1.1, 0.1]\nb = [0.9, 1.1, 0.1]\nbogus = 1\n[mesh.generate]\nsize = 0.1\n' > bad1.toml
expect_exit 2 "unknown key" -- "$CF" study bad1.toml --out b1
expect_out "bad1.toml:4: grid.bogus: unknown key" "unknown key named with its line"
printf '[grid]\na = [0.9, 0.95, 0.05]\nb = [0.9, 0.95, 0.05]\n[mesh.generate]\nsize = 0.1\n' > bad2.toml
expect_exit 2 "grid without the reference" -- "$CF" study bad2.toml --out b2
expect_out "a = b = 1" "missing reference explained"
printf '[growth]\nalpha1 = "fast"\n[mesh.generate]\nsize = 0.1\n' > bad3.toml
expect_exit 2 "wrong type in a model key" -- "$CF" study bad3.toml --out b3
expect_out "bad3.toml:2" "model key error names the line"
printf '[mesh.generate]\nsize = -0.1\n' > bad4.toml
expect_exit 2 "negative mesh size" -- "$CF" study bad4.toml --out b4
expect_out "mesh.generate.size" "negative size names the key"
# More eigenpairs than the reference surface can have: refused once the mesh is known, naming the
# key, before any member runs (every comparison would fail).
printf '[mesh.generate]\nsize = 0.3\n[analysis]\neigenpairs = 500\n' > bad5.toml
expect_exit 2 "eigenpairs beyond the surface's vertices" -- "$CF" study bad5.toml --out b5 --quiet --no-figures
expect_out "bad5.toml:4: analysis.eigenpairs: 500 eigenpairs need at least 502 surface vertices" "eigenpairs named with the line"
ls b5/members/*.h5 2>/dev/null && { echo "FAIL: a member ran although the eigenpairs were refused"; fail=1; }
# A last snapshot no run would reach (1e300 / dt steps, which would also overflow the step count).
printf '[mesh.generate]\nsize = 0.3\n[snapshots]\nt = [0.01, 1e300]\n' > bad6.toml
expect_exit 2 "a snapshot time beyond any run" -- "$CF" study bad6.toml --out b6 --quiet --no-figures
expect_out "bad6.toml:4: snapshots.t: t = 1e+300 is" "snapshot time named with the line"
expect_out "a member would never finish" "the reason given"
ls b6/members/*.h5 2>/dev/null && { echo "FAIL: a member ran although the snapshots were refused"; fail=1; }
# An empty --out is a command-line error.
expect_exit 2 "empty --out" -- "$CF" study "$CFG" --out "" --quiet
expect_out "--out: must not be empty" "empty --out named"
finish
