#!/usr/bin/env bash
# Physical check of the fold wavelength (docs/analysis-pipeline.md, fold descriptors): three
# growth runs of one small graded ellipsoid at cortical thickness H0 = 0.03, 0.042, 0.06 give a
# fold wavelength that grows with H0 (the wrinkle law predicts lambda proportional to H).
# Growth runs at three times the default rate (growth.alpha1 = 5.487, to t = 0.1667: the growth
# factor of the default schedule at t = 0.5) to keep the runs short. Label slow: 192k tets,
# 3507 steps = 6.7e8 tet-steps per run, about 1 min each at the predicted 1.16e7 tet-steps/s.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.03 --graded --core-size 0.1 \
  --fine-depth 0.126 --grade-width 0.18 --algorithm delaunay -o ell.mesh
for H in 0.03 0.042 0.06; do
  expect_exit 0 "simulate H0=$H" -- "$CF" simulate ell.mesh --out "run_$H.h5" --t-end 0.1667 --snapshot-t 0.1667 \
    --set growth.H0=$H --set growth.alpha1=5.487 --checkpoint-seconds 0 --quiet
  expect_exit 0 "analyze H0=$H" -- "$CF" analyze "run_$H.h5"
  expect_out "fold wavelength" "wavelength printed"
done
$PY - run_0.03.h5 run_0.042.h5 run_0.06.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np
H, lam, deg = [0.03, 0.042, 0.06], [], []
for path in sys.argv[1:]:
    f = h5py.File(path, "r")
    last = sorted(f["analysis"].keys())[-1]
    w = f["analysis"][last]["wavelength"]
    # GATE: computed on a map with a few flipped triangles (folded surfaces), still a spectrum
    assert w.attrs["status"] in ("OK", "GATE"), (path, w.attrs["status"])
    lam.append(float(w.attrs["wavelength"])); deg.append(int(w.attrs["degree"]))
    assert f["analysis"][last].attrs["gyrification_index"] > 1.02, (path, "no folds")
print("RESULT H0", H, "degree", deg, "wavelength", ["%.4f" % l for l in lam],
      "lambda/H", ["%.2f" % (l / h) for l, h in zip(lam, H)])
assert lam[0] < lam[1] < lam[2], lam
PYEOF
finish
