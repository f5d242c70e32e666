#!/usr/bin/env bash
# The README's "A real brain in and out", command for command, at a coarse size and a few steps:
# the dHCP fetal brain (../shared/data or data/ from scripts/fetch-data.sh) -> info -> mesh
# from-surface --graded --cortex-elements -> simulate --input-units mm -> analyze -> export
# gifti,vtu --hemisphere both. Checks: every command succeeds; the result records the unit mm;
# nibabel loads the exported GIFTI surface, and the step-0 surface's bounding box is the input
# surface's in its millimetres (within 3 %: the graded remesh of the surface differs from the
# input's facets); the textures and the PVD are there. Skips (77) when the dHCP file or
# nibabel is absent.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
BRAIN="$SHARED_DATA/dhcp_fetal_brain.mesh"
[ -f "$BRAIN" ] || { echo "SKIP: $BRAIN absent (run bash scripts/fetch-data.sh)"; exit 77; }
$PY -c "import numpy, nibabel, h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks numpy/nibabel/h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "info" -- "$CF" info "$BRAIN"
expect_out "1431" "surface vertex count of the dHCP brain"
# The README uses --cortex-elements 1.5; 0.5 keeps this test to seconds (about 5 mm edges).
expect_exit 0 "mesh from-surface --graded" -- "$CF" mesh from-surface "$BRAIN" --graded --cortex-elements 0.5 \
  --threads 2 -o brain.mesh
expect_out "graded: edge " "graded sizes printed"
expect_exit 0 "simulate" -- "$CF" simulate brain.mesh --input-units mm --t-end 0.002 --snapshot-t 0.001 --out run.h5 \
  --quiet
expect_exit 0 "analyze" -- "$CF" analyze run.h5
expect_exit 0 "export" -- "$CF" export run.h5 -o export/ --format gifti,vtu --hemisphere both
expect_out "in the input's mm and frame of brain.mesh" "export says it writes mm"
[ -s run.xdmf ] && [ -s export/run.pvd ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no run.xdmf or export/run.pvd"; fail=1; }

$PY - "$BRAIN" export run.h5 <<'PYEOF' || fail=1
import glob, sys, h5py, numpy as np, nibabel as nib
brain, out, res = sys.argv[1:]
# Netgen neutral: node count, then one "x y z" line per node (all of them lie inside the surface
# or on it, so their bounding box is the surface's).
with open(brain) as fh:
    n = int(fh.readline())
    X = np.array([[float(v) for v in fh.readline().split()] for _ in range(n)])
lo, hi = X.min(0), X.max(0)
f = h5py.File(res, "r")
assert f["mesh/normalization"].attrs["input_units"] == "mm", dict(f["mesh/normalization"].attrs)
s = nib.load(out + "/run_step0.surf.gii")
P = s.agg_data("NIFTI_INTENT_POINTSET")
T = s.agg_data("NIFTI_INTENT_TRIANGLE")
assert P.ndim == 2 and P.shape[1] == 3 and T.shape[1] == 3 and T.max() < P.shape[0]
assert s.meta.get("AnatomicalStructurePrimary") == "Cortex" or \
    s.darrays[0].meta.get("AnatomicalStructurePrimary") == "Cortex", dict(s.meta)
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
