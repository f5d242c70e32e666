#!/usr/bin/env bash
# `cortexfold plot`: a study's figures made again from its summary.h5 alone (a study folder or
# the summary file, --outdir), the figure script found through $CORTEXFOLD_PLOT_SCRIPT and
# through the installed layout <bindir>/../share/cortexfold/plot_study.py before
# $CORTEXFOLD_DATA_DIR, and refusals (no such
# path, a file that is not a summary, an incomplete summary, a missing explicit script, an
# --outdir that is a file) with the right exit code and the path named.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
REAL="$CORTEXFOLD_SOURCE_DIR/scripts/plot_study.py"
$PY -c "import h5py, matplotlib" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/matplotlib"; exit 77; }
cd "$SCRATCH"
is_png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
expect_pngs() {  # DIR DESCRIPTION
  local p
  for p in corr_A1_plain corr_A1_area frob folded_surfaces eigenfunctions; do
    if is_png "$1/$p.png"; then pass_count=$((pass_count + 1)); else echo "FAIL: $2: $1/$p.png missing or not a PNG"; fail=1; fi
  done
}

expect_exit 0 "tiny mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o ell.mesh
printf '[study]\nname = "plotted"\n[mesh]\npath = "ell.mesh"\n[grid]\na_values = [1.0, 1.1]\nb_values = [1.0]\n[snapshots]\nsteps = [10, 20]\n[analysis]\ntextures = ["A1"]\n' > s.toml
expect_exit 0 "study without figures" -- "$CF" study s.toml --out st --quiet --no-figures --jobs 1
[ -e st/figures ] && { echo "FAIL: --no-figures made st/figures"; fail=1; }

expect_exit 0 "plot a study folder" -- "$CF" plot st
expect_out "figures of study 'plotted' (2 x 1 members, 3 steps)" "plot names the study"
expect_pngs st/figures "plot STUDY_DIR"

expect_exit 0 "plot a summary file into --outdir" -- "$CF" plot st/summary.h5 --outdir figs2 --quiet
[ -z "$OUT" ] && pass_count=$((pass_count + 1)) || { echo "FAIL: --quiet printed: $OUT"; fail=1; }
expect_pngs figs2 "plot SUMMARY --outdir"

# Which script is run: a wrapper that leaves a mark (and runs the real script when $REAL is set).
cat > wrap.py <<'PYEOF'
import os, runpy, sys
open(os.environ["MARK"], "w").write(sys.argv[0])
if os.environ.get("REAL"):
    sys.argv[0] = os.environ["REAL"]
    runpy.run_path(os.environ["REAL"], run_name="__main__")
PYEOF
expect_exit 0 "CORTEXFOLD_PLOT_SCRIPT" -- env MARK=mark_env CORTEXFOLD_PLOT_SCRIPT="$SCRATCH/wrap.py" "$CF" plot st --outdir f_env --quiet
[ -f mark_env ] && pass_count=$((pass_count + 1)) || { echo "FAIL: \$CORTEXFOLD_PLOT_SCRIPT was not the script run"; fail=1; }
mkdir -p inst/bin inst/share/cortexfold data_dir
cp "$CF" inst/bin/cortexfold
cp wrap.py inst/share/cortexfold/plot_study.py
expect_exit 0 "installed layout" -- env MARK=mark_inst inst/bin/cortexfold plot st --outdir f_inst --quiet
[ -f mark_inst ] && pass_count=$((pass_count + 1)) || { echo "FAIL: <bindir>/../share/cortexfold/plot_study.py was not the script run"; fail=1; }
cp wrap.py data_dir/plot_study.py
# The installed layout before $CORTEXFOLD_DATA_DIR (host/study/figures.hpp); the mark holds the
# path of the script that ran.
expect_exit 0 "the installed layout before CORTEXFOLD_DATA_DIR" -- env MARK=mark_both CORTEXFOLD_DATA_DIR="$SCRATCH/data_dir" inst/bin/cortexfold plot st --outdir f_both --quiet
grep -q "inst/share/cortexfold/plot_study.py" mark_both 2>/dev/null && pass_count=$((pass_count + 1)) || { echo "FAIL: with both, ran $(cat mark_both 2>/dev/null), not the installed script"; fail=1; }
mkdir -p lone/bin && cp "$CF" lone/bin/cortexfold
expect_exit 0 "CORTEXFOLD_DATA_DIR for a binary without share/" -- env MARK=mark_data CORTEXFOLD_DATA_DIR="$SCRATCH/data_dir" lone/bin/cortexfold plot st --outdir f_data --quiet
grep -q "data_dir/plot_study.py" mark_data 2>/dev/null && pass_count=$((pass_count + 1)) || { echo "FAIL: ran $(cat mark_data 2>/dev/null), not \$CORTEXFOLD_DATA_DIR/plot_study.py"; fail=1; }

# Refusals.
expect_exit 2 "no argument" -- "$CF" plot
expect_exit 2 "no such study" -- "$CF" plot nowhere
expect_out "nowhere: no such file" "missing path named"
[ -e nowhere ] && { echo "FAIL: plot created the missing folder"; fail=1; }
ref=$(ls st/members/a1.0000_b1.0000.h5)
expect_exit 1 "a simulation result is not a summary" -- "$CF" plot "$ref"
expect_out "$ref" "the file named"
cp st/summary.h5 half.h5
$PY -c "import h5py, sys; h5py.File(sys.argv[1], 'r+').attrs['complete'] = 0" half.h5
expect_exit 1 "incomplete summary" -- "$CF" plot half.h5 --outdir f_half
expect_out "half.h5" "incomplete summary named"
[ -e f_half ] && { echo "FAIL: figures folder made for an incomplete summary"; fail=1; }
expect_exit 1 "missing explicit script" -- env CORTEXFOLD_PLOT_SCRIPT=/nonexistent/plot.py "$CF" plot st --outdir f_none
expect_out "/nonexistent/plot.py" "missing script named"
touch afile
expect_exit 2 "--outdir is a file" -- "$CF" plot st --outdir afile
expect_out "afile" "--outdir named"
finish
