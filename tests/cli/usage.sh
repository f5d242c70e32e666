#!/usr/bin/env bash
# Command-line contract: help, exit codes 2 for usage errors and 1 for data errors, `info` on
# a real mesh.
source "$(dirname "$0")/common.sh"

expect_exit 0 "top-level help" -- "$CF" --help
expect_out "info" "help lists info"
for sub in info mesh simulate analyze compare study; do
  expect_exit 0 "$sub --help" -- "$CF" "$sub" --help
done
expect_exit 2 "no subcommand" -- "$CF"
expect_exit 2 "unknown subcommand" -- "$CF" frobnicate
expect_exit 2 "unknown option" -- "$CF" info --no-such-option x.mesh
expect_exit 2 "missing positional" -- "$CF" info
expect_exit 1 "missing file" -- "$CF" info "$SCRATCH/absent.mesh"
expect_out "absent.mesh" "missing file is named"

if [ -f "$SHARED_DATA/dhcp_fetal_brain.mesh" ]; then
  expect_exit 0 "info on dhcp" -- "$CF" info "$SHARED_DATA/dhcp_fetal_brain.mesh"
  expect_out "nodes: 4204  tetrahedra: 20204" "dhcp counts"
  expect_out "surface: 1431 vertices, 2858 triangles" "dhcp surface"
  expect_out "reoriented to positive volume: 20204" "dhcp reoriented"
else
  echo "SKIP part: $SHARED_DATA/dhcp_fetal_brain.mesh absent (../shared not next to the repository)"
fi
finish
