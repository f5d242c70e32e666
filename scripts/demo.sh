#!/usr/bin/env bash
# README command 1: install, build, and run the main job - the embedded default study
# (`cortexfold study`, see `cortexfold study --print-default`) - into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-$(nproc)}"
time ./build/release/cortexfold study --out out
echo "summary: out/summary.h5"
ls -1 out/figures/*.png
