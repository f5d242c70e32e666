#!/usr/bin/env bash
# README command 1: install, build, and run the main job on its embedded default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-$(nproc)}"
mkdir -p out
# Until `cortexfold study` lands: generate the default brain-proportioned ellipsoid and describe it.
./build/release/cortexfold mesh ellipsoid --axes 1,0.8,0.65 --size 0.05 -o out/ellipsoid.mesh
./build/release/cortexfold info out/ellipsoid.mesh
