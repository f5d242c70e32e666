#!/usr/bin/env bash
# ParaView opens what cortexfold writes: a short run (simulate with three snapshots and
# --snapshot-nodes, analyze, export vtu), then ParaView's Python (pvpython under xvfb-run)
# loads the simulate sidecar run.xdmf and the export's run.pvd, lists arrays and time steps
# (asserting names and counts), renders the last step coloured by A2 and checks the PNG is a
# picture (tests/cli/export_paraview.py). xvfb-run's default screen (8-bit) has no GLX visual
# ParaView can use ("bad X server connection"): the test asks for a 24-bit screen with GLX.
# Skips (77) when pvpython or xvfb-run is absent
# (Debian: apt-get install paraview python3-paraview xvfb; scripts/install-deps.sh).
source "$(dirname "$0")/common.sh"
HERE="$(cd "$(dirname "$0")" && pwd)"
for tool in pvpython xvfb-run; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not installed (apt-get install paraview python3-paraview xvfb)"; exit 77; }
done
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.15 --algorithm delaunay -o ell.mesh
expect_exit 0 "simulate" -- "$CF" simulate ell.mesh --out run.h5 --steps 40 --snapshot-steps 20 --snapshot-nodes --quiet
expect_exit 0 "analyze" -- "$CF" analyze run.h5
# The sidecar is refreshed by export --format xdmf so that it lists the analysis textures too.
expect_exit 0 "export" -- "$CF" export run.h5 -o . --format vtu,xdmf
expect_exit 0 "pvpython reads the xdmf and the pvd and renders" -- \
  timeout 600 xvfb-run -a -s "-screen 0 1280x1024x24 +extension GLX +render -noreset" \
  pvpython "$HERE/export_paraview.py" \
  "$PWD/run.xdmf" "$PWD/run.pvd" "$PWD/last_A2.png" 3
echo "$OUT" | grep -E "^(ok|FAIL|xdmf|pvd|png)"
expect_out "ok: more than 50 distinct colours" "rendered picture"
[ -s last_A2.png ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no PNG"; fail=1; }
finish
