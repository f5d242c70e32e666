#!/usr/bin/env bash
# `mesh from-surface` graded and sized from the model (--cortex-elements), surface preparation
# (--subdivide, --smooth-taubin) and the predicted run cost; bad values are usage errors (exit
# 2) naming the option. Small generated surfaces only (a few seconds).
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
# An ellipsoid of semi-axes 2, 1.6, 1.3: its surface's normalisation scale is ~2.
expect_exit 0 "mesh ellipsoid" -- "$CF" mesh ellipsoid --axes 2,1.6,1.3 --size 0.3 --algorithm delaunay \
  --threads 1 -o ell.mesh
expect_out "predicted run to t = 1: dt = " "ellipsoid prints the run cost"

expect_exit 0 "graded from-surface by --cortex-elements" -- "$CF" mesh from-surface ell.mesh \
  --cortex-elements 0.4 --graded --fine-depth 0.2 --grade-width 0.3 --threads 1 -o graded.mesh
expect_out "graded: edge " "graded sizes printed"
expect_out "tet-mesh surface (t = 0)" "bend angles of the result"
expect_out "predicted run to t = 1" "run cost printed"
# size = H(0) / N x scale = 0.042 / 0.4 x scale (default model), and scale ~2.
/usr/bin/python3 - "$OUT" <<'PY' || fail=1
import re, sys
out = sys.argv[1]
m = re.search(r"H\(0\) = ([0-9.eE+-]+) normalised x scale ([0-9.eE+-]+) = ([0-9.eE+-]+) input units; "
              r"surface edge H/0\.4 = ([0-9.eE+-]+) input units = ([0-9.eE+-]+) normalised", out)
if not m:
    print("FAIL: no --cortex-elements size line"); print(out[:2000]); sys.exit(1)
H0, scale, Hin, h, hn = map(float, m.groups())
ok = abs(H0 - 0.042) < 1e-12 and 1.9 < scale < 2.1 and abs(h - 0.042 / 0.4 * scale) < 1e-4 * h \
     and abs(hn - 0.042 / 0.4) < 1e-4
tets = int(re.search(r"tetrahedra: (\d+)", out).group(1))
print(f"H0 {H0} scale {scale} h {h} normalised {hn} tets {tets}")
sys.exit(0 if ok else 1)
PY
[ "$fail" -eq 0 ] && pass_count=$((pass_count + 1))
graded_tets=$(grep -oP 'tetrahedra: \K\d+' <<<"$OUT")

# The same surface size uniform: more tets than graded.
expect_exit 0 "uniform from-surface at the same size" -- "$CF" mesh from-surface ell.mesh \
  --cortex-elements 0.4 --threads 1 -o uniform.mesh
uniform_tets=$(grep -oP 'tetrahedra: \K\d+' <<<"$OUT")
echo "graded $graded_tets tets, uniform $uniform_tets tets"
if [ -n "$graded_tets" ] && [ -n "$uniform_tets" ] && [ "$graded_tets" -lt "$uniform_tets" ]; then
  pass_count=$((pass_count + 1))
else
  echo "FAIL: graded ($graded_tets tets) is not smaller than uniform ($uniform_tets)"; fail=1
fi

# Surface preparation: the volume change of each step is reported.
expect_exit 0 "subdivide + Taubin" -- "$CF" mesh from-surface ell.mesh --subdivide 1 --smooth-taubin 5 \
  --size 0.4 --threads 1 -o prepared.mesh
expect_out "Loop subdivision level(s): enclosed volume" "subdivision volume change"
expect_out "Taubin iterations (lambda 0.5, mu -0.53): enclosed volume" "Taubin volume change"
expect_out "prepared surface:" "bend angles after preparation"

# A model config changes H(0): Tallinen's H0 = 0.084 doubles the edge.
printf '[growth]\nH0 = 0.084\n' > tallinen.toml
expect_exit 0 "--config" -- "$CF" mesh from-surface ell.mesh --cortex-elements 0.6 --config tallinen.toml \
  --threads 1 -o cfg.mesh
expect_out "H(0) = 0.084 normalised" "--config H0 used"

bad() {  # option -- args...
  local opt="$1"; shift 2
  expect_exit 2 "bad $opt: $*" -- "$CF" mesh from-surface ell.mesh "$@" -o bad.mesh
  expect_out "$opt" "message names $opt ($*)"
}
bad --cortex-elements -- --cortex-elements 0
bad --cortex-elements -- --cortex-elements -2
bad --cortex-elements -- --cortex-elements 1.5 --size 0.1
bad --subdivide -- --subdivide -1 --size 0.3
bad --subdivide -- --subdivide 9 --size 0.3
bad --smooth-taubin -- --smooth-taubin -3 --size 0.3
bad --graded -- --graded
bad --graded -- --size 0.3 --core-size 1
bad --core-size -- --size 0.3 --graded --core-size 0.2
bad --grade-width -- --size 0.3 --graded --grade-width 0
bad --fine-depth -- --size 0.3 --graded --fine-depth -1
bad --rate -- --size 0.3 --rate 0
[ ! -e bad.mesh ] || { echo "FAIL: a refused command wrote bad.mesh"; fail=1; }
finish
