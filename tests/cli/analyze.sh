#!/usr/bin/env bash
# `cortexfold analyze run.h5` adds /analysis/<step> to every snapshot (mapped back by M_ab^-1),
# keeps existing groups on a rerun, refuses an incomplete file; `cortexfold compare` on two
# surfaces of a real mesh.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.1 --algorithm delaunay -o ell.mesh
expect_exit 0 "simulate" -- "$CF" simulate ell.mesh --out run.h5 --steps 200 --snapshot-steps 100 --perturb 1.05,0.95 --quiet
expect_exit 0 "analyze" -- "$CF" analyze run.h5
expect_out "3 snapshots analysed OK" "all snapshots OK"
$PY - run.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["complete"] == 1
steps = sorted(f["analysis"].keys())
assert steps == ["000000", "000100", "000200"], steps
for s in steps:
    g = f["analysis"][s]
    assert g.attrs["status"] == "OK", g.attrs["status"]
    assert g.attrs["mapped_back"] == 1
    nv = f["mesh/surface/nodes"].shape[0]
    assert g["textures/A1"].shape == (nv,) and g["eigen/vectors"].shape == (nv, 10)
    lam = g["eigen/values"][()]
    assert abs(lam[0]) < 1e-6 * lam[1] and np.all(np.diff(lam) >= 0), lam
    assert sorted(g["sphere/selected"][()]) == [1, 2, 3], g["sphere/selected"][()]  # a near-ellipsoid
    assert g["sphere"].attrs["flipped"] == 0 and abs(g["sphere"].attrs["degree"] - 1) < 1e-9
# step 0 mapped back is the unperturbed reference surface: the ellipsoid's axes order x > y > z
print("analysis groups ok")
PYEOF
expect_exit 0 "analyze again" -- "$CF" analyze run.h5
expect_out "already analysed, kept" "rerun keeps groups"
cp run.h5 broken.h5
$PY -c "import h5py; f = h5py.File('broken.h5', 'r+'); f.attrs['complete'] = 0"
expect_exit 1 "incomplete file refused" -- "$CF" analyze broken.h5
expect_out "incomplete" "incomplete named"
expect_exit 2 "bad texture" -- "$CF" analyze run.h5 --texture A9
expect_exit 2 "absent step" -- "$CF" analyze run.h5 --steps 150

SHARED="${CORTEXFOLD_SHARED_DIR:-/nonexistent}/data"
if [ -f "$SHARED/dhcp_fetal_brain.mesh" ]; then
  expect_exit 0 "compare a real surface with itself" -- "$CF" compare "$SHARED/dhcp_fetal_brain.mesh" "$SHARED/dhcp_fetal_brain.mesh" --out cmp.h5
  expect_out "u3" "dhcp selection printed"
else
  echo "SKIP part: $SHARED/dhcp_fetal_brain.mesh absent"
fi
finish
