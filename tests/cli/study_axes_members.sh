#!/usr/bin/env bash
# A three-axis product (mechanics.K x a x growth.alpha1, 8 members) on a small ellipsoid: the
# Slurm array has one task per member, `--member K` runs one member, a member interrupted by
# SIGINT resumes from its checkpoint to the bits of an uninterrupted run, the study then runs the
# rest and merges, and the summary is [ns x 2 x 2 x 2] with each member at its own dt (K changes
# dt; the snapshots, given as t, fall on each member's own steps).
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SAME="$CORTEXFOLD_SOURCE_DIR/scripts/h5same.py"
$PY -c "import h5py, matplotlib" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/matplotlib"; exit 77; }
cd "$SCRATCH"

cat > three.toml <<'EOF'
[study]
name = "three"

[mesh.generate]
axes = [1.0, 0.8, 0.65]
size = 0.1
algorithm = "delaunay"

[snapshots]
t = [0.004, 0.008]

[growth]
alpha1 = 3.0

[parallel]
checkpoint_every = 10

[grid]
combine = "product"
[[grid.axis]]
key = "mechanics.K"
values = [5.0, 10.0]
[[grid.axis]]
key = "a"
values = [1.0, 1.05]
[[grid.axis]]
key = "growth.alpha1"
values = [3.0, 3.5]
EOF

expect_exit 0 "--slurm" -- "$CF" study three.toml --out s --slurm --quiet
if grep -q -- "--array=0-7" s/slurm/members.sbatch; then pass_count=$((pass_count + 1))
else echo "FAIL: the Slurm array is not 0-7"; cat s/slurm/members.sbatch; fail=1; fi
expect_exit 2 "--member beyond the grid" -- "$CF" study three.toml --out s --member 8 --quiet
expect_out "the study has members 0..7" "member range named"

# Member 5 = (K = 10, a = 1, alpha1 = 3.5), uninterrupted, in its own folder.
mkdir -p whole && cp s/reference.mesh whole/
expect_exit 0 "--member 5" -- "$CF" study three.toml --out whole --member 5 --quiet
M5="K=10_a=1_alpha1=3.5.h5"
[ -s "whole/members/$M5" ] || { echo "FAIL: --member 5 did not write members/$M5"; ls whole/members; fail=1; }

# The same member interrupted (SIGINT after its first checkpoint), then the whole study: the
# member resumes, the others run, the summary is merged.
mkdir -p run && cp s/reference.mesh run/
"$CF" study three.toml --out run --member 5 --quiet & pid=$!
for _ in $(seq 1 600); do [ -e "run/members/$M5.ckpt.h5" ] && break; sleep 0.1; done
kill -INT "$pid"; wait "$pid"; code=$?
if [ "$code" = 130 ] && [ -e "run/members/$M5.ckpt.h5" ]; then pass_count=$((pass_count + 1))
elif [ "$code" = 0 ]; then echo "NOTE: member 5 finished before the signal (no resume exercised)"
else echo "FAIL: SIGINT gave exit $code with checkpoint $(ls run/members)"; fail=1; fi
expect_exit 0 "the study after the interrupt" -- "$CF" study three.toml --out run --jobs 1
OUT=$($PY "$SAME" "whole/members/$M5" "run/members/$M5" 2>&1) || { echo "FAIL: resumed member differs: $OUT"; fail=1; }
expect_exit 0 "rerun of a complete study" -- "$CF" study three.toml --out run --jobs 1 --no-figures
expect_out "is complete, skipped" "complete members skipped"

$PY - run <<'PYEOF' || fail=1
import sys, json, h5py, numpy as np
d = sys.argv[1]
f = h5py.File(d + "/summary.h5", "r")
keys = json.loads(f["grid/axes"].attrs["keys"])
assert keys == ["mechanics.K", "a", "growth.alpha1"], keys
assert "grid/a" not in f
names = json.loads(f["grid/axes"].attrs["members"])
assert names[5] == "K=10_a=1_alpha1=3.5" and names[0] == "K=5_a=1_alpha1=3" and len(names) == 8, names
assert f.attrs["reference_member"] == 0  # K = 5, a = 1, alpha1 = 3: the base config
for name in ("gi", "frob", "corr/A1/plain", "status/A2"):
    assert f[name].shape == (3, 2, 2, 2), (name, f[name].shape)
C = f["corr/A1/plain"][()]
assert np.all(np.abs(C[:, 0, 0, 0] - 1) < 1e-12), C[:, 0, 0, 0]
dt = f["grid/member_dt"][()]
S = f["grid/member_steps"][()]
assert np.allclose(dt[4:], dt[0] / np.sqrt(2), rtol=1e-12), dt  # dt ~ sqrt(rho / K)
assert np.all(dt[:4] == f.attrs["dt"])
assert np.all(S[:4] == f["steps"][()]), S
# the same model times at the K = 10 members' own steps: both the reference's steps (/t) and
# the members' are the configured times rounded to their own dt, so they agree within half of each
t = f["t"][()]
assert np.all(np.abs(S[4:, 1:] * dt[4:, None] - t[1:]) <= 0.5 * (dt[4:, None] + dt[0]) * (1 + 1e-9)), (S, dt, t)
assert np.all(S[4:, -1] > S[0, -1]), S
m = h5py.File(f"{d}/members/K=10_a=1_alpha1=3.5.h5", "r")
cfg = json.loads(m["config/json"][()])
assert cfg["mechanics"]["K"] == 10.0 and cfg["growth"]["alpha1"] == 3.5, cfg
print("three-axis summary ok")
PYEOF
for png in sweep_gi sweep_corr_A1; do
  [ -s "run/figures/$png.png" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: run/figures/$png.png missing"; ls run/figures; fail=1; }
done
finish
