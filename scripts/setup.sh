#!/usr/bin/env bash
# Installs the dependencies (scripts/install-deps.sh) and builds the release preset.
# Used by scripts/demo.sh and scripts/test.sh (the README's two commands).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
