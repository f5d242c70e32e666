#!/usr/bin/env bash
# A study never reuses member files that do not belong to it: every member result and member
# analysis carries the run hash of what it was computed from; on a rerun a file with another
# hash (the config was edited, a file copied from another grid point) is recomputed with a
# warning, and the summary records the hashes it was built from (member_run_hashes,
# member_analysis_hashes). An unchanged rerun reuses every file.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.25 --algorithm delaunay -o ell.mesh
study_cfg() {  # alpha1 -> a two-member study config
  printf '[study]\nname = "ident"\n[mesh]\npath = "ell.mesh"\n[grid]\na_values = [1.0, 1.05]\nb_values = [1.0]\n[snapshots]\nsteps = [20, 40]\n[analysis]\ntextures = ["A1"]\nrender = false\n[growth]\nalpha1 = %s\n' "$1"
}
study_cfg 1.829 > st.toml
ST=("$CF" study st.toml --out st --quiet --no-figures --jobs 1)
M0=st/members/a1.0000_b1.0000 M1=st/members/a1.0500_b1.0000

expect_exit 0 "first study" -- "${ST[@]}"
cp "$M0.h5" m0_first.h5; cp "$M1.analysis.h5" a1_first.h5; cp st/summary.h5 summary_first.h5
$PY - st/summary.h5 "$M0.h5" "$M1.h5" "$M1.analysis.h5" <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import sys, json, h5py
S, m0, m1, a1 = (h5py.File(p, "r") for p in sys.argv[1:])
rh = json.loads(S.attrs["member_run_hashes"]); ah = json.loads(S.attrs["member_analysis_hashes"])
assert rh == {"a1.0000_b1.0000": m0.attrs["run_hash"], "a1.0500_b1.0000": m1.attrs["run_hash"]}, rh
assert m0.attrs["run_hash"] != m1.attrs["run_hash"]
assert ah["a1.0500_b1.0000"] == a1.attrs["run_hash"]
assert a1.attrs["member_run_hash"] == m1.attrs["run_hash"] and a1.attrs["reference_run_hash"] == m0.attrs["run_hash"]
assert json.loads(m1.attrs["run_identity"])["perturbation.a"] == "1.05"
PYEOF

# An unchanged rerun reuses everything.
expect_exit 0 "unchanged rerun" -- "${ST[@]}"
cmp -s "$M0.h5" m0_first.h5 && cmp -s "$M1.analysis.h5" a1_first.h5 && pass_count=$((pass_count + 1)) \
  || { echo "FAIL: an unchanged rerun rewrote member files"; fail=1; }

# A member file copied from another grid point is recomputed, and so are the analyses built on it.
cp "$M0.h5" "$M1.h5"
expect_exit 0 "rerun over a copied member" -- "$CF" study st.toml --out st --no-figures --jobs 1
expect_out "belongs to another run" "the foreign member is named"
expect_out "perturbation.a (1 in the file, 1.05 in this study)" "the differing key is named"
$PY - "$M1.h5" m0_first.h5 <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import sys, json, h5py
m1, m0 = (h5py.File(p, "r") for p in sys.argv[1:])
assert json.loads(m1.attrs["run_identity"])["perturbation.a"] == "1.05"
assert m1.attrs["run_hash"] != m0.attrs["run_hash"]
PYEOF
# same_analysis A B: the same run hash and the same correlations.
same_analysis() {
  $PY - "$1" "$2" <<'PYEOF'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:])
assert a.attrs["run_hash"] == b.attrs["run_hash"], (a.attrs["run_hash"], b.attrs["run_hash"])
assert a.attrs["a"] == b.attrs["a"] and np.array_equal(a["A1/corr"][()], b["A1/corr"][()])
PYEOF
}
# The recomputed member has the bits of the first one, so its analysis still belongs to it.
same_analysis "$M1.analysis.h5" a1_first.h5 && pass_count=$((pass_count + 1)) || { echo "FAIL: member 1's analysis changed"; fail=1; }

# An analysis file copied from the other member is recomputed.
cp "$M0.analysis.h5" "$M1.analysis.h5"
expect_exit 0 "rerun over a copied analysis" -- "${ST[@]}"
same_analysis "$M1.analysis.h5" a1_first.h5 && pass_count=$((pass_count + 1)) || { echo "FAIL: the copied analysis was kept"; fail=1; }

# An edited model on the same folder: every member and analysis recomputed, the summary's hashes new.
study_cfg 1.85 > st.toml
expect_exit 0 "rerun with an edited config" -- "${ST[@]}"
$PY - st/summary.h5 summary_first.h5 "$M0.h5" "$M1.analysis.h5" <<'PYEOF' && pass_count=$((pass_count + 1)) || fail=1
import sys, json, h5py
S, S0, m0, a1 = (h5py.File(p, "r") for p in sys.argv[1:])
new, old = json.loads(S.attrs["member_run_hashes"]), json.loads(S0.attrs["member_run_hashes"])
assert set(new) == set(old) and all(new[k] != old[k] for k in new), (new, old)
assert json.loads(m0.attrs["run_identity"])["config.growth.alpha1"] == "1.85"
assert a1.attrs["reference_run_hash"] == m0.attrs["run_hash"]
assert json.loads(S.attrs["member_analysis_hashes"]) != json.loads(S0.attrs["member_analysis_hashes"])
PYEOF
finish
