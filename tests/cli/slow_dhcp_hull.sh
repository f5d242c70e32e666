#!/usr/bin/env bash
# Issue 12 (9b), label slow: the convex hull (Qhull) on a real surface over a run. The dHCP fetal
# surface (../shared/data) is meshed uniformly at --size $SIZE (1.9 mm: about 10 000 surface vertices
# and 290 000 tets) and simulated 300 steps with snapshots every 50 steps; every snapshot's
# gyrification index (surface area / convex-hull area) is computed without a failed diagnostic,
# finite and >= 1 (a hull encloses the surface, so its area is at most the surface's), and the
# result is complete. Skips (77) when the shared data is absent. Cost, AMD EPYC (AVX2, FMA),
# OMP_NUM_THREADS=2: 54 s of CPU time in all at 1.9 mm (10 365 surface vertices, 294 433 tets; 253 s
# wall on a loaded 2-core VM); at 2.0 mm (9 365 vertices) meshing 14 s + 300 steps 33 s of CPU; a
# finer size exceeds the 60 s budget (1.7 mm, 12 910 vertices: meshing alone 27 s of CPU).
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SURF="$SHARED_DATA/dhcp_fetal_brain.mesh"
[ -f "$SURF" ] || { echo "SKIP: $SURF is absent (set CORTEXFOLD_SHARED_DIR to the shared folder to run this)"; exit 77; }
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
SIZE="${CORTEXFOLD_DHCP_HULL_SIZE:-1.9}"
STEPS=300
cd "$SCRATCH"
t0=$(date +%s)
expect_exit 0 "mesh from-surface --size $SIZE" -- "$CF" mesh from-surface "$SURF" --size "$SIZE" --algorithm delaunay -o dhcp.mesh
echo "$OUT" | grep -E "^(nodes|surface|time):"
t1=$(date +%s)
expect_exit 0 "simulate $STEPS steps" -- "$CF" simulate dhcp.mesh --out dhcp.h5 --steps $STEPS \
  --snapshot-steps 50,100,150,200,250 --quiet
grep -q "failed diagnostic" <<<"$OUT" && { echo "FAIL: a diagnostic failed: $OUT"; fail=1; }
t2=$(date +%s)
$PY - dhcp.h5 $STEPS <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import math, sys
import h5py
f = h5py.File(sys.argv[1], "r")
steps = int(sys.argv[2])
assert f.attrs["complete"] == 1
nv = f["mesh/surface/nodes"].shape[0]
assert 9_000 <= nv <= 100_000, f"{nv} surface vertices, outside about 1e4..1e5: choose another size"
s = f["snapshots"]
want = [f"{k:06d}" for k in range(0, steps + 1, 50)]
assert sorted(s.keys()) == want, sorted(s.keys())
for k in want:
    a = s[k].attrs
    assert "diagnostic_status" not in a, (k, a["diagnostic_status"])
    gi = float(a["gi"])
    assert math.isfinite(gi) and 1.0 <= gi < 10.0, (k, gi)
    assert a["area"] > 0 and a["volume"] > 0, (k, a["area"], a["volume"])
    print(f"step {k}: GI {gi:.6f}, area {a['area']:.6g}, volume {a['volume']:.6g}")
print(f"{nv} surface vertices, {f['mesh/tets'].shape[0]} tets")
PYEOF
echo "times: mesh $((t1 - t0)) s, simulate $((t2 - t1)) s (OMP_NUM_THREADS=${OMP_NUM_THREADS:-unset})"
finish
