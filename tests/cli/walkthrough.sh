#!/usr/bin/env bash
# The README's "A real brain in and out", command for command, at a coarse size and a few steps:
# the dHCP fetal brain (../shared/data or data/ from scripts/fetch-data.sh) -> info -> mesh
# from-surface --graded --cortex-elements -> simulate --input-units mm -> analyze -> export
# gifti,vtu --hemisphere both. Without the dHCP file the same pipeline runs on a FreeSurfer
# lh.pial written by nibabel (an ellipsoid of semi-axes 45, 55, 40 mm centred at (-30, 12, 8);
# --hemisphere lh). Checks: every command succeeds; the result records the unit mm; nibabel
# loads the exported GIFTI surface with its structure, and the step-0 surface's bounding box is
# the input surface's in its millimetres (within 3 %: the graded remesh of the surface differs
# from the input's facets); the textures and the PVD are there. Skips (77) without nibabel.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import numpy, nibabel, h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks numpy/nibabel/h5py"; exit 77; }
cd "$SCRATCH"
BRAIN="$SHARED_DATA/dhcp_fetal_brain.mesh"
if [ -f "$BRAIN" ]; then
  HEMI=both STRUCT=Cortex SURF_VERTICES=1431
else
  echo "note: $BRAIN absent (bash scripts/fetch-data.sh): the walkthrough runs on a FreeSurfer lh.pial instead"
  BRAIN="$SCRATCH/lh.pial" HEMI=lh STRUCT=CortexLeft SURF_VERTICES=642
  $PY - "$BRAIN" <<'PYEOF' || { echo "FAIL: nibabel could not write lh.pial"; exit 1; }
import sys, numpy as np, nibabel.freesurfer as fs
t = (1 + 5 ** 0.5) / 2
v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
     [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
     [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7],
     [9, 8, 1]]
v = [list(np.array(p) / np.linalg.norm(p)) for p in v]
for _ in range(3):  # icosphere, 642 vertices
    mid = {}
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            p = np.array(v[a]) + np.array(v[b])
            v.append(list(p / np.linalg.norm(p)))
            mid[k] = len(v) - 1
        return mid[k]
    f = [g for a, b, c in f for g in ([a, m(a, b), m(c, a)], [b, m(b, c), m(a, b)], [c, m(c, a), m(b, c)],
                                      [m(a, b), m(b, c), m(c, a)])]
v = np.array(v) * [45.0, 55.0, 40.0] + [-30.0, 12.0, 8.0]
fs.write_geometry(sys.argv[1], v, np.array(f), create_stamp="created by nibabel")
PYEOF
fi
expect_exit 0 "info" -- "$CF" info "$BRAIN"
expect_out "$SURF_VERTICES" "surface vertex count of the input"
# The README uses --cortex-elements 1.5; 0.5 keeps this test to seconds (about 5 mm edges).
expect_exit 0 "mesh from-surface --graded" -- "$CF" mesh from-surface "$BRAIN" --graded --cortex-elements 0.5 \
  --threads 2 -o brain.mesh
expect_out "graded: edge " "graded sizes printed"
expect_exit 0 "simulate" -- "$CF" simulate brain.mesh --input-units mm --t-end 0.002 --snapshot-t 0.001 --out run.h5 \
  --quiet
expect_exit 0 "analyze" -- "$CF" analyze run.h5
expect_exit 0 "export" -- "$CF" export run.h5 -o export/ --format gifti,vtu --hemisphere $HEMI
expect_out "in the input's mm and frame of brain.mesh" "export says it writes mm"
[ -s run.xdmf ] && [ -s export/run.pvd ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no run.xdmf or export/run.pvd"; fail=1; }

$PY - "$BRAIN" export run.h5 $STRUCT <<'PYEOF' || fail=1
import glob, sys, h5py, numpy as np, nibabel as nib
brain, out, res, struct = sys.argv[1:]
if brain.endswith(".mesh"):
    # Netgen neutral: node count, then one "x y z" line per node (all of them lie inside the
    # surface or on it, so their bounding box is the surface's).
    with open(brain) as fh:
        n = int(fh.readline())
        X = np.array([[float(v) for v in fh.readline().split()] for _ in range(n)])
else:
    X = nib.freesurfer.read_geometry(brain)[0]
lo, hi = X.min(0), X.max(0)
f = h5py.File(res, "r")
assert f["mesh/normalization"].attrs["input_units"] == "mm", dict(f["mesh/normalization"].attrs)
s = nib.load(out + "/run_step0.surf.gii")
P = s.agg_data("NIFTI_INTENT_POINTSET")
T = s.agg_data("NIFTI_INTENT_TRIANGLE")
assert P.ndim == 2 and P.shape[1] == 3 and T.shape[1] == 3 and T.max() < P.shape[0]
assert s.meta.get("AnatomicalStructurePrimary") == struct, (dict(s.meta), struct)
plo, phi = P.min(0), P.max(0)
ext = hi - lo
err = np.maximum(np.abs(plo - lo), np.abs(phi - hi)) / ext
print("input bbox", lo.round(2), hi.round(2), "export bbox", plo.round(2), phi.round(2), "rel. err", err.round(4))
assert err.max() < 0.03, err
steps = sorted(int(p.split("_step")[1].split(".")[0]) for p in glob.glob(out + "/run_step*.surf.gii")
               if not p.endswith(".sphere.surf.gii"))
assert len(steps) == 3 and steps[0] == 0, steps
tex = nib.load(out + "/run_step%d.shape.gii" % steps[-1])
names = [a.meta.get("Name") for a in tex.darrays]
assert "A2" in names and "displacement_magnitude" in names, names
assert [a.intent for a in tex.darrays][names.index("A2")] == nib.nifti1.intent_codes["NIFTI_INTENT_SHAPE"]
print("walkthrough checks ok")
PYEOF
[ "$fail" -eq 0 ] && pass_count=$((pass_count + 1))
finish
