#!/usr/bin/env bash
# `cortexfold export`: a short run of a mesh in "millimetres" (the generated ellipsoid scaled by
# 30 and moved off the origin), analysed, exported in every format. Checks: the step-0 surface
# comes back in the input's coordinates to round-off (relative 1e-12) and in normalised units
# with --units normalised; nibabel reads the GIFTI surface and textures; the result records its
# normalisation and input frame; the simulate sidecar names one grid per entity; --step/--t
# choose snapshots; bad options and files are refused with the right exit code. The OFF/STL
# round trip through cortexfold's readers is tests/io/test_export.cpp; ParaView is
# export_paraview.sh.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py, numpy, nibabel" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/numpy/nibabel"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.15 --algorithm delaunay -o unit.mesh
# Netgen neutral: node count, then one "x y z" line per node; scaled and moved (x' = 30 x + c).
$PY - unit.mesh mm.mesh <<'PYEOF'
import sys
lines = open(sys.argv[1]).read().split("\n")
n = int(lines[0])
out = [lines[0]]
for l in lines[1:n + 1]:
    x, y, z = (float(v) for v in l.split())
    out.append("%.17g %.17g %.17g" % (30 * x + 12.5, 30 * y - 7.25, 30 * z + 40.0))
open(sys.argv[2], "w").write("\n".join(out + lines[n + 1:]))
PYEOF
expect_exit 0 "simulate" -- "$CF" simulate mm.mesh --out run.h5 --steps 40 --snapshot-steps 20 --snapshot-nodes --quiet
[ -s run.xdmf ] && pass_count=$((pass_count + 1)) || { echo "FAIL: simulate wrote no run.xdmf"; fail=1; }
expect_exit 0 "xdmf well-formed" -- $PY "$CORTEXFOLD_SOURCE_DIR/scripts/h5check.py" xdmf run.xdmf
expect_out "data items match" "sidecar datasets checked"
expect_exit 0 "analyze" -- "$CF" analyze run.h5
expect_exit 0 "export all formats" -- "$CF" export run.h5 -o out --format gifti,vtu,off,stl,xdmf
expect_out "exported 3 snapshot(s) of run.h5 to out" "export summary"
for s in 0 20 40; do
  for e in surf.gii shape.gii vtu off stl; do
    [ -s out/run_step$s.$e ] && pass_count=$((pass_count + 1)) || { echo "FAIL: out/run_step$s.$e missing"; fail=1; }
  done
done
for e in pvd xdmf; do [ -s out/run.$e ] && pass_count=$((pass_count + 1)) || { echo "FAIL: out/run.$e missing"; fail=1; }; done
grep -q 'format="ascii"' out/run_step40.vtu && { echo "FAIL: VTU has ASCII arrays"; fail=1; }
expect_exit 0 "export normalised" -- "$CF" export run.h5 -o outn --format off --step 0 --units normalised --quiet
expect_exit 0 "export --t" -- "$CF" export run.h5 -o outt --format off --t 1e-9 --quiet
[ -s outt/run_step0.off ] && [ ! -e outt/run_step20.off ] && pass_count=$((pass_count + 1)) || { echo "FAIL: --t 0 chose wrong"; fail=1; }

$PY - mm.mesh out outn run.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np, nibabel as nib, xml.etree.ElementTree as ET
mesh, out, outn, res = sys.argv[1:]
lines = open(mesh).read().split("\n")
n = int(lines[0])
X = np.array([[float(v) for v in l.split()] for l in lines[1:n + 1]])
def read_off(p):
    t = open(p).read().split()
    nv, nf = int(t[1]), int(t[2])
    V = np.array(t[4:4 + 3 * nv], float).reshape(nv, 3)
    F = np.array(t[4 + 3 * nv:], int).reshape(nf, 4)[:, 1:]
    return V, F
V0, F0 = read_off(out + "/run_step0.off")
# every exported step-0 vertex is an input node, to round-off
d = np.sqrt(((V0[:, None, :] - X[None, :, :]) ** 2).sum(-1)).min(1)
scale = np.abs(X - X.mean(0)).max()
assert d.max() <= 1e-12 * scale, (d.max(), scale)
Vn, _ = read_off(outn + "/run_step0.off")
assert abs(np.abs(Vn).max() - 1.0) < 0.05 and np.abs(Vn.mean(0)).max() < 0.1, (np.abs(Vn).max(), Vn.mean(0))
assert np.allclose(Vn * scale + X.mean(0), V0, rtol=0, atol=1e-12 * scale)
f = h5py.File(res, "r")
g = f["mesh/normalization"]
assert g.attrs["input_file"] == "mm.mesh" and g.attrs["input_units"] == "unknown", dict(g.attrs)
assert np.array_equal(g["rotation"][()], np.eye(3))
assert np.allclose(g["center"][()], X.mean(0), rtol=1e-13) and abs(g.attrs["scale"] - scale) <= 1e-13 * scale
# GIFTI: nibabel reads the surface (float32) and the textures
s = nib.load(out + "/run_step40.surf.gii")
P = s.agg_data("NIFTI_INTENT_POINTSET"); T = s.agg_data("NIFTI_INTENT_TRIANGLE")
V40, F40 = read_off(out + "/run_step40.off")
assert P.shape == V40.shape and np.array_equal(T, F40) and np.allclose(P, V40, rtol=1e-6, atol=1e-5 * scale)
tex = nib.load(out + "/run_step40.shape.gii")
names = [a.meta.get("Name") for a in tex.darrays]
for want in ("displacement_magnitude", "A1", "A1_curv", "A2"):
    assert want in names, names
m = tex.darrays[names.index("displacement_magnitude")].data
assert m.shape == (V40.shape[0],) and np.allclose(m, np.linalg.norm(V40 - V0, axis=1), rtol=1e-6, atol=1e-9 * scale)
assert m.max() > 0
# A2 in input units: 1/length scaled by 1/s from the stored (normalised) texture
a2 = tex.darrays[names.index("A2")].data
assert np.allclose(a2, f["analysis/000040/textures/A2"][()] / scale, rtol=1e-6, atol=1e-6 * abs(a2).max())
# PVD: the three steps at their model times
ts = [float(e.get("timestep")) for e in ET.parse(out + "/run.pvd").getroot().iter("DataSet")]
want = [f["snapshots/%06d" % s].attrs["t"] for s in (0, 20, 40)]
assert ts == want, (ts, want)
# the sidecar written by simulate: one "surface" and one "volume" temporal collection, grids named alike
for x in ("run.xdmf", out + "/run.xdmf"):
    dom = ET.parse(x).getroot().find("Domain")
    top = dom.findall("Grid")
    assert [g.get("Name") for g in top] == ["surface", "volume"], [g.get("Name") for g in top]
    for c in top:
        assert c.get("CollectionType") == "Temporal" and len(c.findall("Grid")) == 3
        assert {g.get("Name") for g in c.findall("Grid")} == {c.get("Name")}
vol = ET.parse("run.xdmf").getroot().find("Domain").findall("Grid")[1]
geo = [g.find("Geometry/DataItem").text for g in vol.findall("Grid")]
assert geo == ["run.h5:/snapshots/%06d/node_positions" % s for s in (0, 20, 40)], geo
attrs = [a.get("Name") for a in ET.parse(out + "/run.xdmf").getroot().find("Domain").find("Grid").find("Grid").findall("Attribute")]
assert "A2" in attrs, attrs
print("export checks ok")
PYEOF

# GIFTI metadata: structure from --hemisphere, secondary Pial, GeometricType, intents, and the
# analysis' sphere map as its own Spherical surface.
expect_exit 0 "export gifti --hemisphere rh" -- "$CF" export run.h5 -o outg --format gifti --step 40 --hemisphere rh
expect_out "note: GIFTI readers (Workbench, FreeSurfer) take coordinates as mm" "unknown units noted for GIFTI"
$PY - outg run.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np, nibabel as nib
out, res = sys.argv[1:]
def meta(img):  # the POINTSET array's metadata over the file's
    m = dict(img.meta)
    m.update(img.get_arrays_from_intent("NIFTI_INTENT_POINTSET")[0].meta)
    return m
s = nib.load(out + "/run_step40.surf.gii")
m = meta(s)
assert m.get("AnatomicalStructurePrimary") == "CortexRight", m
assert m.get("AnatomicalStructureSecondary") == "Pial" and m.get("GeometricType") == "Anatomical", m
tex = nib.load(out + "/run_step40.shape.gii")
assert tex.meta.get("AnatomicalStructurePrimary") == "CortexRight", dict(tex.meta)
code = nib.nifti1.intent_codes
intents = {a.meta.get("Name"): a.intent for a in tex.darrays}
assert intents["displacement_magnitude"] == code["NIFTI_INTENT_NONE"], intents
for n in ("A1", "A1_curv", "A2"):
    assert intents[n] == code["NIFTI_INTENT_SHAPE"], intents
smoothed = [n for n in intents if n.endswith("_smoothed")]
assert smoothed and all(intents[n] == code["NIFTI_INTENT_SHAPE"] for n in smoothed), intents
f = h5py.File(res, "r")
sph = "analysis/000040/sphere/coords"
assert sph in f, "the analysis of step 40 stored no sphere map: " + f["analysis/000040/sphere"].attrs["status"]
sp = nib.load(out + "/run_step40.sphere.surf.gii")
m = meta(sp)
assert m.get("GeometricType") == "Spherical" and m.get("AnatomicalStructurePrimary") == "CortexRight", m
P = sp.agg_data("NIFTI_INTENT_POINTSET")
assert np.allclose(P, f[sph][()], rtol=0, atol=1e-6), abs(P - f[sph][()]).max()
assert np.array_equal(sp.agg_data("NIFTI_INTENT_TRIANGLE"), s.agg_data("NIFTI_INTENT_TRIANGLE"))
print("gifti metadata checks ok")
PYEOF
[ -e outg/run_step40.off ] && { echo "FAIL: --format gifti wrote OFF"; fail=1; }
expect_exit 2 "bad --hemisphere" -- "$CF" export run.h5 -o bad --format gifti --hemisphere middle
expect_out "CortexLeft" "accepted structure names listed"

# --input-units: recorded in the result, and export writes in that unit and says so.
expect_exit 0 "simulate --input-units um" -- "$CF" simulate mm.mesh --out um.h5 --steps 0 --input-units um --quiet
expect_exit 0 "export um" -- "$CF" export um.h5 -o outu --format off
expect_out "in the input's um and frame of mm.mesh" "export names the recorded unit"
$PY -c "import h5py,sys; u=h5py.File('um.h5','r')['mesh/normalization'].attrs['input_units']; sys.exit(0 if u=='um' else 1)" \
  && pass_count=$((pass_count + 1)) || { echo "FAIL: um.h5 does not record input_units um"; fail=1; }
[ -s um.xdmf ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no um.xdmf"; fail=1; }
expect_exit 2 "bad --input-units" -- "$CF" simulate mm.mesh --out bad.h5 --steps 0 --input-units inch
expect_out "--input-units 'inch'" "bad unit named"

# refusals
expect_exit 2 "unknown format" -- "$CF" export run.h5 -o bad --format gifti,obj
expect_out "unknown format 'obj'" "format named"
expect_exit 2 "absent step" -- "$CF" export run.h5 -o bad --step 7
expect_out "no snapshot at that step (steps stored: 0 20 40)" "steps listed"
expect_exit 2 "bad units" -- "$CF" export run.h5 -o bad --units inches
echo x > afile
expect_exit 2 "--out is a file" -- "$CF" export run.h5 -o afile
expect_out "is not a folder" "folder asked for"
expect_exit 1 "not HDF5" -- "$CF" export mm.mesh -o bad
expect_exit 1 "missing file" -- "$CF" export nothere.h5 -o bad
expect_exit 2 "no --out" -- "$CF" export run.h5
finish
