#!/usr/bin/env bash
# README command 2: install, build, and run the whole test suite with OMP_NUM_THREADS=2.
# CI (.ci/run) runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export OMP_NUM_THREADS=2
ctest --preset release
