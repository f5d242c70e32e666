#!/usr/bin/env bash
# Label slow: the real-brain studies shipped in studies/dhcp-*.toml can be set up from the
# repository alone. scripts/make-study-meshes.sh meshes the dHCP surface (../shared/data or
# data/) into the graded study mesh and must reproduce the SHA-256 documented there (gmsh's
# Delaunay 3-D algorithm is deterministic); then every shipped real-brain study plans its Slurm
# array on that mesh (`study --slurm`, which validates the config, loads the mesh and estimates
# each member's cost without running it): 9, 25 and 121 members. Skips (77) when the dHCP mesh is
# absent. Cost: about 70 s of CPU (the meshing; AMD EPYC, AVX2).
source "$(dirname "$0")/common.sh"
SRC="${CORTEXFOLD_SOURCE_DIR:?}"
SURF="$SHARED_DATA/dhcp_fetal_brain.mesh"
[ -f "$SURF" ] || { echo "SKIP: $SURF is absent (set CORTEXFOLD_SHARED_DIR to the shared folder to run this)"; exit 77; }
cd "$SCRATCH"
mkdir -p data studies
cp "$SURF" data/
expect_exit 0 "make-study-meshes.sh" -- bash "$SRC/scripts/make-study-meshes.sh" --cortexfold "$CF" --data "$SCRATCH/data"
expect_out "SHA-256 ok" "the study mesh is the documented one"
grep -E "^(nodes|surface):" data/dhcp-graded.mesh.log
expect_exit 0 "second run keeps the mesh" -- bash "$SRC/scripts/make-study-meshes.sh" --cortexfold "$CF" --data "$SCRATCH/data"
expect_out "is in place" "a mesh with the right hash is kept"
expect_exit 2 "bad argument" -- bash "$SRC/scripts/make-study-meshes.sh" --bogus
for pair in dhcp-3x3:8 dhcp-band:24 dhcp-paper:120; do
  name=${pair%%:*}; last=${pair##*:}
  cp "$SRC/studies/$name.toml" studies/
  expect_exit 0 "study $name --slurm" -- "$CF" study "studies/$name.toml" --slurm -o "out-$name"
  if grep -q -- "--array=0-$last" "out-$name/slurm/members.sbatch" 2>/dev/null; then
    pass_count=$((pass_count + 1))
  else
    echo "FAIL: $name: members.sbatch lacks --array=0-$last"; head -20 "out-$name/slurm/members.sbatch"; fail=1
  fi
done
finish
