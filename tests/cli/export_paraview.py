# Run by export_paraview.sh under `xvfb-run -a pvpython`: ParaView's own readers open the XDMF
# sidecar and the PVD series of a short run; prints what they see and renders the last step
# coloured by A2 into a PNG, then measures that picture (vtkPNGReader: no PIL needed).
# argv: XDMF PVD PNG EXPECTED_STEPS
import os
import sys
from paraview.simple import (Xdmf3ReaderS, PVDReader, Show, ColorBy, GetActiveViewOrCreate, ResetCamera,
                             SaveScreenshot, UpdatePipeline)
from paraview import servermanager as sm
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

xdmf, pvd, png, nsteps = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
ok = True


def check(cond, what):
    global ok
    print(("ok: " if cond else "FAIL: ") + what)
    ok = ok and cond


def blocks(d):
    out = []
    it = d.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        b = it.GetCurrentDataObject()
        pd = b.GetPointData()
        kind = {5: "surface", 10: "volume"}.get(b.GetCellType(0) if b.GetNumberOfCells() else -1, "?")
        out.append((kind, b.GetNumberOfPoints(), b.GetNumberOfCells(),
                    sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())), b.GetBounds()))
        it.GoToNextItem()
    return out


x = Xdmf3ReaderS(FileName=[xdmf])
x.UpdatePipelineInformation()
ts = list(x.TimestepValues)
print("xdmf times", ts, "point arrays", list(x.PointData.keys()), "cell arrays", list(x.CellData.keys()))
check(len(ts) == nsteps, "xdmf has %d time steps" % nsteps)
check("A2" in x.PointData.keys(), "xdmf point array A2")
check("tet_domain" in x.CellData.keys(), "xdmf cell array tet_domain")
names, extents = [], []
for t in ts:
    x.UpdatePipeline(t)
    bl = blocks(sm.Fetch(x))
    print("xdmf t=%.6g" % t, [(b[0], b[1], b[2]) for b in bl])
    names.append([b[:3] for b in bl])
    extents.append([b[4][1] - b[4][0] for b in bl])
# ParaView 5.11 labels the blocks Block0, Block1 (it does not carry XDMF grid names): block 0 is
# the triangle surface and block 1 the tet volume at every step, with the same sizes.
check(all(n == names[0] for n in names) and [b[0] for b in names[0]] == ["surface", "volume"],
      "xdmf blocks: triangles then tets, the same at every step")
check(extents[0] != extents[-1], "xdmf geometry changes between the first and last step")

p = PVDReader(FileName=pvd)
p.UpdatePipelineInformation()
pts = list(p.TimestepValues)
arrays = list(p.PointData.keys())
print("pvd times", pts, "point arrays", arrays)
check(len(pts) == nsteps and all(abs(a - b) <= 1e-12 * max(1.0, abs(b)) for a, b in zip(pts, ts)),
      "pvd has the xdmf's %d times" % nsteps)
for want in ("A2", "A1", "displacement_magnitude", "displacement"):
    check(want in arrays, "pvd point array " + want)

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [480, 360]
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.OrientationAxesVisibility = 0
view.ViewTime = pts[-1]
UpdatePipeline(time=pts[-1], proxy=p)
disp = Show(p, view)
ColorBy(disp, ("POINTS", "A2"))
disp.RescaleTransferFunctionToDataRange(True, False)
ResetCamera(view)
SaveScreenshot(png, view, ImageResolution=[480, 360])

r = vtkPNGReader()
r.SetFileName(png)
r.Update()
img = r.GetOutput()
w, h, _ = img.GetDimensions()
a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(int)
bg = a[0, 0]
fg = np.any(a != bg, axis=2)
colours = len({tuple(c) for c in a[fg].tolist()})
print("png %dx%d: %.1f%% non-background pixels, %d distinct colours" % (w, h, 100.0 * fg.mean(), colours))
check(fg.mean() > 0.05, "more than 5% of the picture is the surface")
check(colours > 50, "more than 50 distinct colours (a colour map, not a flat fill)")
# os._exit: ParaView 5.11's teardown of the render window under Xvfb ends in "X Error ...
# GLXBadContext" and exit 1 after everything above has run; the verdict is ours.
sys.stdout.flush()
os._exit(0 if ok else 1)
