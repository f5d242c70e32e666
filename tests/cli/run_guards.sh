#!/usr/bin/env bash
# Issue 12, the run side: requests that could never finish or name impossible values are refused
# up front with the numbers (exit 2); every output path is checked before any work (a device node,
# a FIFO, a folder, the input mesh, the other output: exit 2, nothing replaced); a failed
# per-snapshot diagnostic keeps the run (result written, GI NaN + diagnostic_status, exit 0);
# temporaries of killed writers are removed by the next run; `analyze` recomputes failed groups,
# refuses a file without snapshots (exit 1) and a bad --smooth-time (exit 2).
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.25 --algorithm delaunay -o ell.mesh
SIM=("$CF" simulate ell.mesh --quiet)

# ---- 4. Run length and option values.
expect_exit 2 "--t-end 1e308" -- "${SIM[@]}" --out r.h5 --t-end 1e308
expect_out "steps, more than the 1000000000" "step count predicted from T/dt, with the numbers"
expect_out "dt = " "dt named"
expect_exit 2 "--t-end nan" -- "${SIM[@]}" --out r.h5 --t-end nan
expect_out "--t-end nan: the end time must be a finite model time > 0" "nan named"
expect_exit 2 "--t-end inf" -- "${SIM[@]}" --out r.h5 --t-end inf
expect_exit 2 "mechanics.dt = 1e-300" -- "${SIM[@]}" --out r.h5 --t-end 1 --set mechanics.dt=1e-300
expect_out "1e+300 steps" "tiny dt: the step count in the message"
expect_exit 2 "--steps beyond the cap" -- "${SIM[@]}" --out r.h5 --steps 99999999999
expect_out "more than the 1000000000 steps" "step cap named"
expect_exit 2 "--steps -1" -- "${SIM[@]}" --out r.h5 --steps -1
expect_out "--steps -1: the number of steps must be >= 0" "what is wrong with -1"
expect_exit 2 "snapshot after the end" -- "${SIM[@]}" --out r.h5 --steps 10 --snapshot-steps 5,20
expect_out "--snapshot-steps 20: after the last step 10" "late snapshot refused, not dropped"
expect_exit 2 "snapshot time after the end" -- "${SIM[@]}" --out r.h5 --steps 10 --snapshot-t 5
expect_out "--snapshot-t 5: after the end of the run" "late snapshot time refused"
expect_exit 2 "snapshot time nan" -- "${SIM[@]}" --out r.h5 --steps 10 --snapshot-t nan
expect_exit 2 "--perturb 1e200,1e200" -- "${SIM[@]}" --out r.h5 --steps 10 --perturb 1e200,1e200
expect_out "is outside [0.001, 1000]" "perturbation range named"
expect_exit 2 "--perturb 1e-200,1" -- "${SIM[@]}" --out r.h5 --steps 10 --perturb 1e-200,1
[ -e r.h5 ] && { echo "FAIL: a refused run left r.h5"; fail=1; }

# ---- 5. Output paths, all refused before the mesh is read (exit 2), nothing replaced.
mkfifo fifo_out
mkdir dir_out
if mknod dev_out c 1 3 2>/dev/null; then  # a private copy of the null device, never /dev/null itself
  expect_exit 2 "--out a device node" -- "${SIM[@]}" --out dev_out --steps 10
  expect_out "is a character device" "device named"
  [ -c dev_out ] && pass_count=$((pass_count + 1)) || { echo "FAIL: the device node was replaced"; fail=1; }
  ln -s dev_out dev_link
  expect_exit 2 "--out a link to a device" -- "${SIM[@]}" --out dev_link --steps 10
  [ -c dev_out ] && [ -L dev_link ] && pass_count=$((pass_count + 1)) || { echo "FAIL: the link or device changed"; fail=1; }
  expect_exit 2 "--checkpoint a device node" -- "${SIM[@]}" --out ok.h5 --checkpoint dev_out --steps 10
else
  echo "SKIP part: mknod not permitted here"
fi
expect_exit 2 "--out a FIFO" -- timeout 20 "${SIM[@]}" --out fifo_out --steps 10
expect_out "is a FIFO" "FIFO named"
[ -p fifo_out ] && pass_count=$((pass_count + 1)) || { echo "FAIL: the FIFO was replaced"; fail=1; }
expect_exit 2 "--out a folder" -- "${SIM[@]}" --out dir_out --steps 100000
expect_out "--out dir_out is a folder" "folder refused before the run"
cp ell.mesh mesh_before
expect_exit 2 "--out the input mesh" -- "${SIM[@]}" --out ell.mesh --steps 10
expect_out "is the input mesh" "input collision named"
expect_exit 2 "--out the input mesh by another name" -- "${SIM[@]}" --out ./sub/../ell.mesh --steps 10
ln -s ell.mesh mesh_link
expect_exit 2 "--out a symbolic link to the input" -- "${SIM[@]}" --out mesh_link --steps 10
cmp -s ell.mesh mesh_before && pass_count=$((pass_count + 1)) || { echo "FAIL: the input mesh changed"; fail=1; }
printf '[growth]\nalpha1 = 1.8\n' > run.toml
expect_exit 2 "--out the --config file" -- "${SIM[@]}" --out run.toml --config run.toml --steps 10
expect_exit 2 "--checkpoint equal to --out" -- "${SIM[@]}" --out same.h5 --checkpoint same.h5 --steps 10
expect_out "--checkpoint same.h5 is also --out same.h5" "collision of the two outputs named"
expect_exit 2 "--checkpoint equal to --out by another spelling" -- "${SIM[@]}" --out same.h5 --checkpoint "$PWD/./same.h5" --steps 10
expect_exit 2 "--checkpoint the input mesh" -- "${SIM[@]}" --out same.h5 --checkpoint ell.mesh --steps 10
[ -e same.h5 ] && { echo "FAIL: a refused run left same.h5"; fail=1; }
expect_exit 1 "--out in a missing folder" -- "${SIM[@]}" --out no/such/r.h5 --steps 10
expect_out "does not exist" "missing folder named"

# ---- 9a. A failed diagnostic keeps the run: injected hull failure at step 20.
OUT=$(CORTEXFOLD_TEST_FAIL_DIAGNOSTIC=20 "$CF" simulate ell.mesh --out diag.h5 --steps 40 --snapshot-steps 20 2>&1); code=$?
[ $code -eq 0 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: failed diagnostic: exit $code"; echo "$OUT" | tail -5; fail=1; }
expect_out "failed diagnostic" "the failure is warned"
$PY - diag.h5 <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import sys, math, h5py
f = h5py.File(sys.argv[1], "r")
assert f.attrs["complete"] == 1
s = f["snapshots"]
assert sorted(s.keys()) == ["000000", "000020", "000040"], list(s.keys())
bad = s["000020"]
assert math.isnan(bad.attrs["gi"]), bad.attrs["gi"]
assert "convex hull" in bad.attrs["diagnostic_status"], bad.attrs["diagnostic_status"]
assert bad.attrs["area"] > 0 and bad.attrs["volume"] > 0
assert bad["surface_positions"].shape[0] == f["mesh/surface/nodes"].shape[0]
for k in ("000000", "000040"):
    assert "diagnostic_status" not in s[k].attrs and 0.9 < s[k].attrs["gi"] < 1.1
PYEOF
# The same failure before a checkpoint: the resumed run keeps the status.
CORTEXFOLD_TEST_FAIL_DIAGNOSTIC=20 "${SIM[@]}" --out diag2.h5 --steps 40 --snapshot-steps 20 --checkpoint-every 30 >/dev/null 2>&1
$PY -c "import h5py,math,sys; f=h5py.File('diag2.h5','r'); g=f['snapshots/000020']; sys.exit(0 if math.isnan(g.attrs['gi']) and 'diagnostic_status' in g.attrs else 1)" \
  && pass_count=$((pass_count + 1)) || { echo "FAIL: diag2.h5 lacks the failed-diagnostic status"; fail=1; }

# ---- Stale temporaries of dead writers are removed; those of live processes are kept.
sleep 0 & dead=$!; wait $dead
touch "keep.h5.ckpt.h5.tmp-$dead" "keep.h5.tmp-$dead" "keep.h5.ckpt.h5.tmp-$$"
expect_exit 0 "run beside stale temporaries" -- "${SIM[@]}" --out keep.h5 --steps 10
[ ! -e "keep.h5.ckpt.h5.tmp-$dead" ] && [ ! -e "keep.h5.tmp-$dead" ] && pass_count=$((pass_count + 1)) \
  || { echo "FAIL: stale temporaries of pid $dead left: $(ls | grep tmp-)"; fail=1; }
[ -e "keep.h5.ckpt.h5.tmp-$$" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: a live process's temporary was removed"; fail=1; }

# ---- 8. analyze: failed groups are recomputed, files without snapshots refused, bad --smooth-time refused.
expect_exit 0 "a result" -- "${SIM[@]}" --out an.h5 --steps 40 --snapshot-steps 20
expect_exit 2 "--smooth-time nan" -- "$CF" analyze an.h5 --smooth-time nan
expect_out "--smooth-time nan" "nan named"
expect_exit 2 "--smooth-time -1" -- "$CF" analyze an.h5 --smooth-time -1
expect_exit 2 "--smooth-time 0" -- "$CF" analyze an.h5 --smooth-time 0
$PY -c "import h5py; f = h5py.File('an.h5', 'r+'); g = f.create_group('analysis/000020'); g.attrs['status'] = 'EIGEN: injected failure'"
expect_exit 0 "analyze over a failed group" -- "$CF" analyze an.h5
expect_out "step 20: the earlier analysis failed (EIGEN: injected failure), recomputed" "failed group recomputed"
expect_out "3 snapshots analysed OK" "all OK after the recompute"
expect_exit 0 "analyze again, same options" -- "$CF" analyze an.h5
expect_out "already analysed, kept" "OK groups kept"
expect_exit 0 "analyze with another smoothing time" -- "$CF" analyze an.h5 --smooth-time 0.001
expect_out "another smoothing time, recomputed" "groups of other options recomputed"
$PY -c "import h5py; f = h5py.File('an.h5', 'r'); assert all(abs(f['analysis'][s]['textures/A1_smoothed'].attrs['T'] - 0.001) < 1e-15 for s in f['analysis'])" \
  && pass_count=$((pass_count + 1)) || { echo "FAIL: --smooth-time 0.001 not recorded"; fail=1; }
cp an.h5 empty.h5
$PY -c "import h5py; f = h5py.File('empty.h5', 'r+'); del f['snapshots']; del f['analysis']"
expect_exit 1 "analyze a file without snapshots" -- "$CF" analyze empty.h5
expect_out "holds no snapshots" "no snapshots named"
finish
