#!/usr/bin/env bash
# [[grid.axis]] sweeps end to end on a small generated ellipsoid and few steps:
#   1. the axes a and b written as [[grid.axis]] reproduce the [grid] a/b study bit for bit
#      (member results, member analyses, summary numbers, member names and run hashes);
#   2. a one-axis sweep over growth.H0 runs through summary and figures, with the summary layout
#      of docs/hdf5-schema.md §5.2 and each member simulating its own H0;
#   3. bad axis configs are refused with exit 2 naming the key.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SAME="$CORTEXFOLD_SOURCE_DIR/scripts/h5same.py"
$PY -c "import h5py, matplotlib" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/matplotlib"; exit 77; }
cd "$SCRATCH"

COMMON='[mesh.generate]
axes = [1.0, 0.8, 0.65]
size = 0.1
algorithm = "delaunay"

[snapshots]
steps = [40, 80]

[growth]
alpha1 = 3.0

[parallel]
checkpoint_every = 20
'
printf '[study]\nname = "ab-old"\n%s\n[grid]\na_values = [1.0, 1.1]\nb_values = [0.9, 1.0]\n' "$COMMON" > old.toml
printf '[study]\nname = "ab-old"\n%s\n[[grid.axis]]\nkey = "a"\nvalues = [1.0, 1.1]\n[[grid.axis]]\nkey = "perturbation.b"\nvalues = [0.9, 1.0]\n' "$COMMON" > new.toml

# 1. The same study in both syntaxes.
expect_exit 0 "[grid] a/b study" -- "$CF" study old.toml --out old --quiet --no-figures
mkdir -p new && cp old/reference.mesh new/   # the same mesh file, as a rerun would have
expect_exit 0 "[[grid.axis]] a, b study" -- "$CF" study new.toml --out new --quiet --no-figures
names_old=$(cd old/members && ls *.h5 | sort | tr '\n' ' ')
names_new=$(cd new/members && ls *.h5 | sort | tr '\n' ' ')
if [ "$names_old" = "$names_new" ] && grep -q "a1.1000_b0.9000.h5" <<<"$names_old"; then pass_count=$((pass_count + 1))
else echo "FAIL: member files differ: '$names_old' vs '$names_new'"; fail=1; fi
for f in old/members/*.h5; do
  n=$(basename "$f")
  case "$n" in
    *.analysis.h5) groups=(--group /) ;;
    *) groups=() ;;
  esac
  OUT=$($PY "$SAME" "$f" "new/members/$n" "${groups[@]}" 2>&1) || { echo "FAIL: $n differs: $OUT"; fail=1; }
done
OUT=$($PY "$SAME" old/summary.h5 new/summary.h5 --group /corr --group /corr_reverse --group /frob --group /frob_A \
  --group /norm_b --group /gi --group /status --group /selection --group /map --group /grid --group /steps --group /t \
  --group /render 2>&1) || { echo "FAIL: summaries differ: $OUT"; fail=1; }
$PY - old new <<'PYEOF' || fail=1
import sys, json, h5py
o, n = (h5py.File(d + "/summary.h5", "r") for d in sys.argv[1:3])
for k in ("member_run_hashes", "member_analysis_hashes", "reference_member", "dt"):
    assert o.attrs[k] == n.attrs[k], (k, o.attrs[k], n.attrs[k])
assert json.loads(o["members_json"][()]) == json.loads(n["members_json"][()])
for f in (o, n):  # the (a, b) layout, plus the axes
    assert list(f["grid/a"][()]) == [1.0, 1.1] and list(f["grid/b"][()]) == [0.9, 1.0]
    assert f["gi"].shape == (3, 2, 2), f["gi"].shape
    assert json.loads(f["grid/axes"].attrs["keys"]) == ["a", "b"]
    assert f["grid/axes"].attrs["combine"] == "product"
    assert f["grid/axes/1"].attrs["key"] == "b" and list(f["grid/axes/1"][()]) == [0.9, 1.0]
    assert json.loads(f["grid/axes"].attrs["members"])[2] == "a1.1000_b0.9000"
print("a/b in both syntaxes: identical")
PYEOF

# 2. One axis over growth.H0 (the reference: the model's default 0.042), through the figures.
printf '[study]\nname = "h0"\n%s\n[[grid.axis]]\nkey = "growth.H0"\nvalues = [0.03, 0.042, 0.06]\n' "$COMMON" > h0.toml
mkdir -p h0 && cp old/reference.mesh h0/
expect_exit 0 "growth.H0 sweep" -- "$CF" study h0.toml --out h0 --quiet
$PY - h0 <<'PYEOF' || fail=1
import sys, json, h5py, numpy as np
d = sys.argv[1]
f = h5py.File(d + "/summary.h5", "r")
assert f.attrs["complete"] == 1
assert "grid/a" not in f and "grid/b" not in f, "the (a, b) datasets belong to the (a, b) study only"
g = f["grid/axes"]
assert json.loads(g.attrs["keys"]) == ["growth.H0"] and g.attrs["combine"] == "product"
assert json.loads(g.attrs["members"]) == ["H0=0.03", "H0=0.042", "H0=0.06"], g.attrs["members"]
assert g["0"].attrs["key"] == "growth.H0" and list(g["0"][()]) == [0.03, 0.042, 0.06]
assert f.attrs["reference_member"] == 1
assert list(f["steps"][()]) == [0, 40, 80]
for name in ("gi", "frob", "corr/A1/plain", "corr/A2/area", "status/A1"):
    assert f[name].shape == (3, 3), (name, f[name].shape)
assert f["selection/A1"].shape == (3, 3, 3)
assert f["grid/member_steps"].shape == (3, 3) and np.all(f["grid/member_steps"][()] == [0, 40, 80])
assert np.all(f["grid/member_dt"][()] == f.attrs["dt"])
for tex in ("A1", "A2"):
    C = f[f"corr/{tex}/plain"][()]
    assert np.all(np.abs(C[:, 1] - 1.0) < 1e-12), ("reference with itself", tex, C[:, 1])
    assert np.all(np.isfinite(C)), C
# Each member simulated its own H0: recorded in its result, and the folds differ.
for name, h0 in (("H0=0.03", 0.03), ("H0=0.06", 0.06)):
    m = h5py.File(f"{d}/members/{name}.h5", "r")
    cfg = json.loads(m["config/json"][()])
    assert cfg["growth"]["H0"] == h0, cfg["growth"]
    assert cfg["mechanics"]["a"] > 0  # the study's estimated spacing, shared by every member
gi = f["gi"][()]
assert gi[-1, 0] != gi[-1, 2], gi
assert np.all(gi[0] == gi[0, 1]), gi[0]  # step 0: the same mesh for every member
print("H0 sweep summary ok")
PYEOF
for png in sweep_gi sweep_corr_A1 sweep_corr_A2; do
  p="h0/figures/$png.png"
  if [ ! -s "$p" ] || [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
    echo "FAIL: $p missing or not a PNG"; ls h0/figures; fail=1
  else pass_count=$((pass_count + 1)); fi
done
[ -e h0/figures/corr_A1_plain.png ] && { echo "FAIL: (a, b) heatmaps drawn for an H0 sweep"; fail=1; }

# 2b. [analysis] wavelength = true on the same sweep: the simulations are reused (same run
# hashes), the analyses redone; the summary holds every member's fold wavelength, and the
# reference's equals what `cortexfold analyze` computes on its result file.
printf '%s\n[analysis]\nwavelength = true\n' "$(cat h0.toml)" > h0w.toml
cp -r h0 h0w
expect_exit 0 "growth.H0 sweep with wavelength" -- "$CF" study h0w.toml --out h0w
expect_out "member 0 (H0=0.03) is complete, skipped" "member runs reused"
cp "h0w/members/H0=0.042.h5" ref_copy.h5
expect_exit 0 "analyze the reference member" -- "$CF" analyze ref_copy.h5 --quiet
$PY - h0w ref_copy.h5 <<'PYEOF' || fail=1
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1] + "/summary.h5", "r")
W, D = f["wavelength"][()], f["wavelength_degree"][()]
assert W.shape == (3, 3) and D.shape == (3, 3), (W.shape, D.shape)
assert np.all(np.isfinite(W[1:])) and np.all(W[1:] > 0), W
assert np.all(D[1:] >= 3), D  # l_min = 3
a = h5py.File(sys.argv[2], "r")["analysis"]
steps = list(f["steps"][()])
for k, s in enumerate(steps):
    w = a[f"{s:06d}"]["wavelength"]
    assert w.attrs["status"] in ("OK", "GATE"), (s, w.attrs["status"])
    assert abs(float(w.attrs["wavelength"]) - W[k, 1]) <= 1e-12 * W[k, 1], (s, float(w.attrs["wavelength"]), W[k, 1])
    assert int(w.attrs["degree"]) == D[k, 1], (s, int(w.attrs["degree"]), D[k, 1])
m = h5py.File(sys.argv[1] + "/members/H0=0.06.analysis.h5", "r")
assert np.array_equal(m["wavelength"][()], W[:, 2], equal_nan=True)
o = h5py.File("h0/summary.h5", "r")
assert "wavelength" not in o, "a study without [analysis] wavelength stores none"
assert np.array_equal(o["gi"][()], f["gi"][()]) and np.array_equal(o["corr/A1/plain"][()], f["corr/A1/plain"][()])
print("wavelength sweep ok:", W[-1])
PYEOF
p="h0w/figures/sweep_wavelength.png"
if [ -s "$p" ]; then pass_count=$((pass_count + 1)); else echo "FAIL: $p missing"; ls h0w/figures; fail=1; fi

# 3. Bad axes: exit 2, the key named.
printf '%s\n[[grid.axis]]\nkey = "growth.h0"\nvalues = [0.03, 0.042]\n' "$COMMON" > bad1.toml
expect_exit 2 "unknown axis key" -- "$CF" study bad1.toml --out b1 --quiet
expect_out "unknown key 'growth.h0'; did you mean 'growth.H0'?" "closest key suggested"
printf '%s\n[[grid.axis]]\nkey = "growth.H0"\nvalues = [0.03, 0.06]\n' "$COMMON" > bad2.toml
expect_exit 2 "reference not on the grid" -- "$CF" study bad2.toml --out b2 --quiet
expect_out "the reference member (growth.H0 = 0.042) is not a grid point" "reference named"
printf '%s\n[grid]\ncombine = "zip"\n[[grid.axis]]\nkey = "growth.H0"\nvalues = [0.042]\n[[grid.axis]]\nkey = "a"\nvalues = [1.0, 1.1]\n' "$COMMON" > bad3.toml
expect_exit 2 "zip of unequal axes" -- "$CF" study bad3.toml --out b3 --quiet
expect_out "combine = \"zip\" pairs the axes" "zip lengths explained"
ls b1 b2 b3 2>/dev/null | grep -q members && { echo "FAIL: a refused study created member files"; fail=1; }
finish
