#!/usr/bin/env bash
# Connectome Workbench opens what `cortexfold export --format gifti` writes: a short run of a
# generated ellipsoid, analysed (A1/A2 textures and the spectral sphere map), exported as GIFTI
# with --hemisphere lh; `wb_command -file-information` on the surface, the sphere map and the
# texture file must recognise the structure (CortexLeft), the surface types (Anatomical,
# Spherical; secondary Pial) and the texture maps, and print no "Invalid". Skips (77) when
# wb_command is absent (Debian: apt-get install connectome-workbench; scripts/install-deps.sh).
source "$(dirname "$0")/common.sh"
command -v wb_command >/dev/null ||
  { echo "SKIP: wb_command not installed (apt-get install connectome-workbench)"; exit 77; }
export QT_QPA_PLATFORM=offscreen
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.15 --algorithm delaunay -o ell.mesh
expect_exit 0 "simulate" -- "$CF" simulate ell.mesh --out run.h5 --steps 20 --snapshot-steps 10 --input-units mm --quiet
expect_exit 0 "analyze" -- "$CF" analyze run.h5
expect_exit 0 "export gifti lh" -- "$CF" export run.h5 -o wb --format gifti --step 20 --hemisphere lh
for e in surf.gii shape.gii sphere.surf.gii; do
  [ -s wb/run_step20.$e ] && pass_count=$((pass_count + 1)) || { echo "FAIL: wb/run_step20.$e missing"; fail=1; }
done
info() {  # file -- wb_command's report in $OUT, which names no "Invalid"
  expect_exit 0 "wb_command -file-information $1" -- wb_command -file-information "$1"
  if grep -qi "invalid" <<<"$OUT"; then
    echo "FAIL: wb_command reports something Invalid for $1:"; grep -i invalid <<<"$OUT"; fail=1
  else
    pass_count=$((pass_count + 1))
  fi
}
info wb/run_step20.surf.gii
expect_out "CortexLeft" "surface structure recognised"
expect_out "Anatomical" "surface type Anatomical"
expect_out "Pial" "secondary type Pial"
grep -qE "Normal Vectors Correct: +true" <<<"$OUT" && pass_count=$((pass_count + 1)) ||
  { echo "FAIL: Workbench finds the normals of the exported surface wrong"; fail=1; }
info wb/run_step20.sphere.surf.gii
expect_out "CortexLeft" "sphere structure recognised"
expect_out "Spherical" "sphere type Spherical"
info wb/run_step20.shape.gii
expect_out "CortexLeft" "texture structure recognised"
for m in displacement_magnitude A1 A1_curv A2; do expect_out "$m" "texture map $m listed"; done
finish
