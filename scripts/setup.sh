#!/usr/bin/env bash
# Installs the dependencies (scripts/install-deps.sh) and builds the release preset.
#   setup.sh --tier main   the main tier only, and only the `cortexfold` target (tests,
#                          benchmarks and the MPI driver off): scripts/demo.sh, README command 1;
#   setup.sh --tier test   (default) every package, every target: scripts/test.sh, README command 2.
set -euo pipefail
cd "$(dirname "$0")/.."
tier=test
case "${1:-}" in
  --tier) tier="${2:-}" ;;
  --tier=*) tier="${1#--tier=}" ;;
  "") ;;
  *) echo "setup: unknown argument '$1' (use --tier main|test)" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh --tier "$tier"
if [ "$tier" = main ]; then
  # GoogleTest and Benchmark are not installed in this tier: their CMake parts stay off.
  cmake --preset release -DCORTEXFOLD_BUILD_TESTS=OFF -DCORTEXFOLD_BUILD_BENCH=OFF -DCORTEXFOLD_WITH_MPI=OFF
  cmake --build --preset release --target cortexfold
else
  # Explicit ON: a build folder configured by the main tier has them OFF in its cache.
  cmake --preset release -DCORTEXFOLD_BUILD_TESTS=ON -DCORTEXFOLD_BUILD_BENCH=ON -DCORTEXFOLD_WITH_MPI=ON
  cmake --build --preset release
fi
