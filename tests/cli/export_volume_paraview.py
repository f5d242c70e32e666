# Run by export_volume_paraview.sh under `xvfb-run -a pvpython`: ParaView's own readers open
# (1) the volume series of `cortexfold export --volume` (PVDReader) and check its arrays' names
# and ranges, and (2) the input-frame sidecar run.physical.xdmf (the Xdmf 2 "XDMF Reader") and
# compare its positions at t = 0 with the input mesh's coordinates.
# argv: VOLUME_PVD PHYSICAL_XDMF INPUT_NODES_NPY NODE_INPUT_ID_NPY SURF_TO_NODE_NPY H0_MM ALPHA_LAST EXPECTED_STEPS
import os
import sys
import numpy as np
from paraview.simple import PVDReader, XDMFReader
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

pvd, xdmf, nodes_npy, ids_npy, s2n_npy = sys.argv[1:6]
h0, alpha_last, nsteps = float(sys.argv[6]), float(sys.argv[7]), int(sys.argv[8])
ok = True


def check(cond, what):
    global ok
    print(("ok: " if cond else "FAIL: ") + what)
    ok = ok and cond


def leaves(d):
    if hasattr(d, "NewIterator"):
        it = d.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            yield it.GetCurrentDataObject()
            it.GoToNextItem()
    else:
        yield d


def arr(data, name):
    a = data.GetArray(name)
    return None if a is None else vtk_to_numpy(a)


inp = np.load(nodes_npy)          # input file's node coordinates, file order
ids = np.load(ids_npy)            # internal node -> input node
s2n = np.load(s2n_npy)            # surface vertex -> internal node

# ---- (1) the volume series
p = PVDReader(FileName=pvd)
p.UpdatePipelineInformation()
ts = list(p.TimestepValues)
print("volume pvd times", ts, "point arrays", list(p.PointData.keys()), "cell arrays", list(p.CellData.keys()))
check(len(ts) == nsteps, "volume pvd has %d time steps" % nsteps)
for want in ("depth", "cortex", "displacement"):
    check(want in p.PointData.keys(), "volume point array " + want)
for want in ("g", "domain"):
    check(want in p.CellData.keys(), "volume cell array " + want)
p.UpdatePipeline(ts[0])
v0 = next(leaves(sm.Fetch(p)))
check(v0.GetNumberOfCells() > 0 and v0.GetCellType(0) == 10, "volume cells are tetrahedra")
x0 = vtk_to_numpy(v0.GetPoints().GetData())
depth = arr(v0.GetPointData(), "depth")
cortex = arr(v0.GetPointData(), "cortex")
g0 = arr(v0.GetCellData(), "g")
# depth = distance to the nearest surface vertex at t = 0 (the model's definition), in mm:
# recomputed here by brute force from the points ParaView read.
surf = x0[s2n]
ref = np.array([np.min(np.linalg.norm(surf - x, axis=1)) for x in x0])
err = np.max(np.abs(depth - ref))
print("depth range [%.6g, %.6g] mm, max |depth - brute force| = %.3g" % (depth.min(), depth.max(), err))
check(depth.min() == 0.0 and err <= 1e-9 * depth.max(), "depth is the distance to the surface at t = 0")
check(set(np.unique(cortex).tolist()) == {0.0, 1.0}, "cortex takes the values 0 and 1")
check(np.array_equal(cortex == 1.0, depth < h0), "cortex = 1 exactly where depth < H(0) = %.6g mm" % h0)
check(np.all(g0 == 1.0), "g = 1 at t = 0 (alpha(0) = 0)")
p.UpdatePipeline(ts[-1])
vl = next(leaves(sm.Fetch(p)))
gl = arr(vl.GetCellData(), "g")
dl = arr(vl.GetPointData(), "displacement")
xl = vtk_to_numpy(vl.GetPoints().GetData())
print("last step: g range [%.6g, %.6g], alpha = %.6g, max |displacement| %.3g mm" %
      (gl.min(), gl.max(), alpha_last, np.abs(dl).max()))
check(gl.min() >= 1.0 and gl.max() <= 1.0 + alpha_last and gl.max() > 1.0 + 0.5 * alpha_last,
      "g at the last step in [1, 1 + alpha(t)] and reaching above 1 + alpha/2 in the cortex")
check(np.allclose(dl, xl - x0, rtol=0, atol=1e-12 * np.abs(x0).max()), "displacement = x - x(t0)")

# ---- (2) the input-frame sidecar
x = XDMFReader(FileNames=[xdmf])
x.UpdatePipelineInformation()
xt = list(x.TimestepValues)
check(len(xt) == nsteps and np.allclose(xt, ts, rtol=1e-12, atol=0), "physical xdmf has the %d times" % nsteps)
scale = np.abs(inp).max()
for t, label in ((xt[0], "first"), (xt[-1], "last")):
    x.UpdatePipeline(t)
    blocks = list(leaves(sm.Fetch(x)))
    kinds = {b.GetCellType(0): b for b in blocks if b.GetNumberOfCells()}
    check(set(kinds) == {5, 10}, "physical xdmf at the %s step: a triangle and a tet block" % label)
    vol = vtk_to_numpy(kinds[10].GetPoints().GetData())
    srf = vtk_to_numpy(kinds[5].GetPoints().GetData())
    check(kinds[10].GetPoints().GetDataType() == 11, "physical xdmf points are float64")
    ev = np.abs(vol - inp[ids]).max() / scale
    es = np.abs(srf - inp[ids[s2n]]).max() / scale
    print("%s step t=%.6g: max |x - input| / max|input|: volume %.3g, surface %.3g" % (label, t, ev, es))
    if label == "first":
        # ParaView 5.11's Xdmf 2 reader evaluates the Function in single precision (measured
        # 7e-7 relative here); the constants themselves reproduce the input to 1e-14
        # (tests/cli/export_units.sh evaluates them in float64 against 1e-9).
        check(ev <= 2e-6 and es <= 2e-6, "positions at t = 0 are the input mesh's coordinates (2e-6 relative, the reader's float32)")
        check(np.array_equal(srf, vol[s2n]), "surface vertices coincide with their volume nodes")
    else:
        check(ev > 1e-6, "positions at the last step have moved (the geometry follows the time step)")
        check(np.allclose(vol, xl, rtol=0, atol=2e-6 * scale), "physical xdmf volume = export --volume positions (2e-6: the reader's float32)")
sys.stdout.flush()
# os._exit: ParaView 5.11's teardown under Xvfb may end in a GLX error and exit 1 after all of
# the above; the verdict is ours.
os._exit(0 if ok else 1)
