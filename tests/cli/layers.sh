#!/usr/bin/env bash
# The folder layering (scripts/check_layers.py): every folder includes only the folders its
# library links (kernels/ below host/, core < mesh < io, gen < output < analysis < sim < study
# < cli), so the folder graph has no cycle; and the checker refuses a tree where host/mesh
# includes host/io.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
SRC="${CORTEXFOLD_SOURCE_DIR:-$(dirname "$0")/../..}"
expect_exit 0 "the source tree follows the link order" -- "$PY" "$SRC/scripts/check_layers.py" "$SRC"
expect_out "no cycle" "ok line"
expect_out "host/mesh      -> host/core kernels" "host/mesh includes only core and kernels"
mkdir -p "$SCRATCH/tree/host/mesh" "$SCRATCH/tree/host/io"
cp "$SRC/CMakeLists.txt" "$SCRATCH/tree/"
printf '#include "host/io/mesh_io.hpp"\n' > "$SCRATCH/tree/host/mesh/x.cpp"
printf '#include "host/mesh/tet_mesh.hpp"\n' > "$SCRATCH/tree/host/io/y.cpp"
expect_exit 1 "a mesh -> io include is refused" -- "$PY" "$SRC/scripts/check_layers.py" "$SCRATCH/tree"
expect_out "host/mesh includes host/io (host/mesh/x.cpp:1)" "violation named with file and line"
finish
