#!/usr/bin/env bash
# README command 1: install what the main job needs (scripts/install-deps.sh --tier main),
# build only the `cortexfold` target, and run the main job - the embedded default study
# (`cortexfold study`, see `cortexfold study --print-default`) - into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --tier main
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-$(nproc)}"
time ./build/release/cortexfold study --out out
echo "summary: out/summary.h5"
ls -1 out/figures/*.png
