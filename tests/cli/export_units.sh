#!/usr/bin/env bash
# Length units recorded in mesh files (host/io/mesh_io_units.hpp, docs/export.md): `mesh
# from-surface` of a FreeSurfer surface (mm) writes the record into VTU and Medit files and says
# a Netgen file cannot hold it; simulate takes the record as the default of --input-units
# (result /mesh/normalization@input_units), --input-units overrides it, a record of an unknown
# unit is refused (exit 1, file and line); simulate writes run.xdmf and run.physical.xdmf; a
# study member gets both sidecars and the unit of its mesh file, and gets deleted sidecars back
# on a rerun without being recomputed. Skips (77) without nibabel/h5py.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import nibabel.freesurfer, h5py" 2>/dev/null || { echo "SKIP: $PY lacks nibabel or h5py"; exit 77; }
cd "$SCRATCH"
$PY - <<'EOF' || { echo "FAIL: nibabel could not write lh.pial"; exit 1; }
import numpy as np, nibabel.freesurfer as fs
t = (1 + 5 ** 0.5) / 2
v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
     [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
     [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7],
     [9, 8, 1]]
v = [list(np.array(p) / np.linalg.norm(p)) for p in v]
for _ in range(2):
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
fs.write_geometry('lh.pial', np.array(v) * 40.0 + np.array([3.5, -20.0, 11.0]), np.array(f))
EOF
units_of() { $PY -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['mesh/normalization'].attrs['input_units'])" "$1"; }
check_units() {  # FILE WANT WHAT
  local got; got=$(units_of "$1")
  [ "$got" = "$2" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: $3: input_units '$got', expected '$2'"; fail=1; }
}

expect_exit 0 "from-surface to VTU" -- timeout 300 "$CF" mesh from-surface lh.pial --size 0 -o lh.vtu
expect_out "units: mm (of lh.pial) recorded in lh.vtu" "VTU records the unit"
grep -q "<!-- cortexfold-length-unit: mm -->" lh.vtu && pass_count=$((pass_count + 1)) || { echo "FAIL: no record in lh.vtu"; fail=1; }
expect_exit 0 "from-surface to Medit" -- timeout 300 "$CF" mesh from-surface lh.pial --size 0 -o lh_medit.mesh --format medit
expect_out "recorded in lh_medit.mesh" "Medit records the unit"
expect_exit 0 "from-surface to Netgen" -- timeout 300 "$CF" mesh from-surface lh.pial --size 0 -o lh.mesh
expect_out "a Netgen neutral file cannot record it: give \`cortexfold simulate lh.mesh --input-units mm\`" "Netgen: the advice"
grep -q "cortexfold-length-unit" lh.mesh && { echo "FAIL: a record in the Netgen file"; fail=1; } || pass_count=$((pass_count + 1))
# The files with a record still read as meshes, with the surface's coordinates.
expect_exit 0 "info lh.vtu" -- "$CF" info lh.vtu
expect_out "bounding box (input units): [-36.5, 43.5] x [-60, 20] x [-29, 51]" "the VTU keeps the millimetres"
expect_exit 0 "info lh_medit.mesh" -- "$CF" info lh_medit.mesh
expect_out "bounding box (input units): [-36.5, 43.5] x [-60, 20] x [-29, 51]" "the Medit file keeps the millimetres"

expect_exit 0 "simulate the VTU" -- "$CF" simulate lh.vtu --out vtu.h5 --steps 4 --quiet
check_units vtu.h5 mm "the VTU's record is the default"
for f in vtu.xdmf vtu.physical.xdmf; do
  [ -s "$f" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: simulate wrote no $f"; fail=1; }
done
expect_exit 0 "simulate the Medit file" -- "$CF" simulate lh_medit.mesh --out medit.h5 --steps 4 --quiet
check_units medit.h5 mm "the Medit record is the default"
expect_exit 0 "simulate --input-units um" -- "$CF" simulate lh.vtu --out um.h5 --steps 4 --quiet --input-units um
check_units um.h5 um "--input-units overrides the record"
expect_exit 0 "simulate the Netgen file" -- "$CF" simulate lh.mesh --out netgen.h5 --steps 4 --quiet
check_units netgen.h5 unknown "a Netgen file records no unit"
sed 's/cortexfold-length-unit: mm/cortexfold-length-unit: furlong/' lh.vtu > furlong.vtu
expect_exit 1 "a record of an unknown unit" -- "$CF" simulate furlong.vtu --out f.h5 --steps 4 --quiet
expect_out "furlong.vtu:2: cortexfold-length-unit: 'furlong' is not a length unit" "bad record named with its line"
# The physical sidecar's constants map the stored positions back to the input millimetres.
$PY - <<'EOF' || fail=1
import h5py, numpy as np, xml.etree.ElementTree as ET
f = h5py.File("vtu.h5", "r")
root = ET.parse("vtu.physical.xdmf").getroot()
assert root.get("Version") == "2.0", root.get("Version")
grid = root.find("Domain").find("Grid").find("Grid")
geo = grid.find("Geometry")
assert geo.get("GeometryType") == "X_Y_Z", geo.attrib
x = f[grid.find("Geometry/DataItem/DataItem[@ItemType='HyperSlab']/DataItem[@Format='HDF']").text.split(":")[1]][()]
out = []
for k, fn in enumerate(geo.findall("DataItem")):
    assert fn.get("ItemType") == "Function", fn.attrib
    consts = [float(d.text) for d in fn.findall("DataItem[@Format='XML']")]
    cols = [int(h.find("DataItem[@Format='XML']").text.split()[1]) for h in fn.findall("DataItem[@ItemType='HyperSlab']")]
    assert fn.get("Function") == "$0" + "".join("+$%d*$%d" % (2 * i + 1, 2 * i + 2) for i in range(len(cols))), fn.get("Function")
    out.append(consts[0] + sum(c * x[:, j] for c, j in zip(consts[1:], cols)))
phys = np.stack(out, axis=1)
s2n = f["mesh/surface/nodes"][()]
import nibabel.freesurfer as fs
inp = fs.read_geometry("lh.pial")[0]
# from-surface keeps the surface's vertices as mesh nodes: each surface vertex is at an input vertex
d = np.array([np.min(np.linalg.norm(inp - p, axis=1)) for p in phys])
assert d.max() <= 1e-9 * np.abs(inp).max(), d.max()
print("physical sidecar constants ok: max distance to an input vertex %.3g mm" % d.max())
EOF

# A study on the VTU: the member's result records mm and has both sidecars.
cat > units.toml <<EOF
[study]
name = "units"
out = "study-out"
[mesh]
path = "$PWD/lh.vtu"
[grid]
a = [1.0, 1.0, 0.1]
b = [0.9, 1.0, 0.1]
[snapshots]
steps = [4]
EOF
expect_exit 0 "study on the VTU" -- "$CF" study units.toml --out study-out --quiet --jobs 1
member=$(ls study-out/members/*.h5 2>/dev/null | grep -v -e '\.ckpt\.' -e '\.analysis\.' | head -1)
if [ -n "$member" ]; then
  check_units "$member" mm "a study member takes its mesh file's unit"
  for e in xdmf physical.xdmf; do
    [ -s "${member%.h5}.$e" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no ${member%.h5}.$e"; fail=1; }
  done
  # A complete member whose sidecars are gone (deleted, or made by an older cortexfold) gets
  # them back on the next run, without being recomputed.
  before=$(sha256sum "$member" | cut -d' ' -f1)
  rm -f "${member%.h5}.xdmf" "${member%.h5}.physical.xdmf"
  expect_exit 0 "study rerun after deleting a member's sidecars" -- "$CF" study units.toml --out study-out --quiet --jobs 1
  for e in xdmf physical.xdmf; do
    [ -s "${member%.h5}.$e" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: the rerun did not write ${member%.h5}.$e back"; fail=1; }
  done
  [ "$(sha256sum "$member" | cut -d' ' -f1)" = "$before" ] && pass_count=$((pass_count + 1)) ||
    { echo "FAIL: the rerun recomputed the complete member $member"; fail=1; }
else
  echo "FAIL: the study wrote no member result"; fail=1
fi
finish
