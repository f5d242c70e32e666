#!/usr/bin/env bash
# ParaView opens the volume export and the input-frame sidecar: a small ellipsoid mesh moved to
# millimetre-like coordinates (x 55 + (12.25, -30.5, 18)), simulate --snapshot-nodes --input-units
# mm (which writes run.xdmf and run.physical.xdmf), export --volume; then ParaView's Python
# (tests/cli/export_volume_paraview.py) reads run.volume.pvd (arrays depth, cortex, displacement,
# g, domain and their ranges: depth against a brute-force distance, cortex = depth < H(0), g = 1
# at t = 0 and within [1, 1 + alpha] later) and run.physical.xdmf with the Xdmf 2 reader (positions
# at t = 0 equal the input file's coordinates to 1e-9 relative; the last step moved and equals the
# volume export). Skips (77) when pvpython or xvfb-run is absent (Debian: paraview
# python3-paraview xvfb).
source "$(dirname "$0")/common.sh"
HERE="$(cd "$(dirname "$0")" && pwd)"
PY=/usr/bin/python3
for tool in pvpython xvfb-run; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not installed (apt-get install paraview python3-paraview xvfb)"; exit 77; }
done
$PY -c "import h5py, numpy" 2>/dev/null || { echo "SKIP: h5py/numpy missing under $PY"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.15 --algorithm delaunay -o ell.mesh -q
# The same mesh in other coordinates: the normalisation then has a centre and a scale to undo.
$PY - <<'PYEOF' || fail=1
lines = open("ell.mesh").read().split("\n")
n = int(lines[0])
c = (12.25, -30.5, 18.0)
for i in range(1, n + 1):
    x = [float(v) for v in lines[i].split()]
    lines[i] = " ".join("%.17g" % (55.0 * x[k] + c[k]) for k in range(3))
open("brain.mesh", "w").write("\n".join(lines))
PYEOF
expect_exit 0 "simulate" -- "$CF" simulate brain.mesh --out run.h5 --steps 200 --snapshot-steps 100 --snapshot-nodes \
  --input-units mm --quiet
[ -s run.physical.xdmf ] && pass_count=$((pass_count + 1)) || { echo "FAIL: simulate wrote no run.physical.xdmf"; fail=1; }
expect_exit 0 "export --volume" -- "$CF" export run.h5 -o out --format vtu --volume
expect_out "vtu,volume" "export names the volume"
# The input file's coordinates and the id maps, for the client-side comparison.
$PY - <<'PYEOF' || fail=1
import h5py, numpy as np
lines = open("brain.mesh").read().split("\n")
n = int(lines[0])
np.save("input_nodes.npy", np.array([[float(v) for v in lines[i].split()] for i in range(1, n + 1)]))
f = h5py.File("run.h5", "r")
np.save("node_input_id.npy", f["mesh/node_input_id"][()].astype(np.int64))
np.save("surf_to_node.npy", f["mesh/surface/nodes"][()].astype(np.int64))
s = f["mesh/normalization"].attrs["scale"]
h0 = f["snapshots/000000"].attrs["H"] * s
alpha = f["snapshots/000200"].attrs["alpha"]
open("params.txt", "w").write("%.17g %.17g\n" % (h0, alpha))
PYEOF
read -r H0MM ALPHA < params.txt
expect_exit 0 "pvpython reads the volume series and the physical sidecar" -- \
  timeout 600 xvfb-run -a -s "-screen 0 1280x1024x24 +extension GLX +render -noreset" \
  pvpython "$HERE/export_volume_paraview.py" "$PWD/out/run.volume.pvd" "$PWD/run.physical.xdmf" \
  "$PWD/input_nodes.npy" "$PWD/node_input_id.npy" "$PWD/surf_to_node.npy" "$H0MM" "$ALPHA" 3
echo "$OUT" | grep -E "^(ok|FAIL|volume|depth|last|first|physical)"
expect_out "ok: positions at t = 0 are the input mesh's coordinates" "physical positions at t = 0"
if grep -q "^FAIL" <<<"$OUT"; then fail=1; fi
finish
