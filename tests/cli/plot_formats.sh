#!/usr/bin/env bash
# `cortexfold plot --format/--dpi` on synthetic summaries (tests/cli/plot_synthetic_summary.py,
# docs/hdf5-schema.md §5.2): every figure in every requested format (PNG signature, PDF and SVG
# headers), the PNG size following --dpi, the 11 x 11 = 121-member layout (the drift plot as a
# median with percentile bands, a grid tick at every value) and the 3 x 3 one (one line per
# member), and refusals of a bad --format or --dpi naming the value (exit 2).
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
GEN="$CORTEXFOLD_SOURCE_DIR/tests/cli/plot_synthetic_summary.py"
$PY -c "import h5py, matplotlib" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py/matplotlib"; exit 77; }
cd "$SCRATCH"
STEMS="corr_A1_plain corr_A1_area corr_A2_plain corr_A2_area frob frob_grid folded_surfaces eigenfunctions"
check() {  # CONDITION-COMMAND... DESCRIPTION(last)
  local desc="${*: -1}"
  if "${@:1:$#-1}"; then pass_count=$((pass_count + 1)); else echo "FAIL: $desc"; fail=1; fi
}
magic() { head -c "$2" "$1" | od -An -c | tr -d ' \n'; }
is_png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
is_pdf() { [ -s "$1" ] && [ "$(head -c 5 "$1")" = "%PDF-" ] && tail -c 64 "$1" | grep -q '%%EOF'; }
is_svg() { [ -s "$1" ] && head -c 200 "$1" | grep -q '^<?xml' && grep -q '<svg' "$1" && tail -c 20 "$1" | grep -q '</svg>'; }
png_width() { $PY -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); print(struct.unpack('>I', d[16:20])[0])" "$1"; }

$PY "$GEN" s121.h5 --na 11 --nb 11 || { echo "FAIL: generator"; exit 1; }
$PY "$GEN" s9.h5 --na 3 --nb 3 || { echo "FAIL: generator"; exit 1; }

expect_exit 0 "121 members, three formats" -- "$CF" plot s121.h5 -o f121 --format png,pdf,svg --dpi 60
expect_out "figures of study 'synthetic' (11 x 11 members, 4 steps)" "plot names the grid"
for s in $STEMS; do
  check is_png "f121/$s.png" "f121/$s.png is not a PNG"
  check is_pdf "f121/$s.pdf" "f121/$s.pdf is not a complete PDF"
  check is_svg "f121/$s.svg" "f121/$s.svg is not a complete SVG"
done
check [ "$(ls f121 | wc -l)" -eq 24 ] "f121 holds $(ls f121 | wc -l) files, not 8 figures x 3 formats"
# SVG text stays text: the layout can be read back.
check grep -q '>median<' f121/frob.svg "121 members: the drift plot has no median"
check grep -q '>5-95 %<' f121/frob.svg "121 members: the drift plot has no 5-95 % band"
for v in 0.9 0.92 0.98 1 1.08 1.1; do
  check grep -q ">$v<" f121/corr_A1_plain.svg "121 members: no tick at the grid value $v"
done
check grep -q '>n/a<' f121/corr_A1_plain.svg "the NaN cell is not marked n/a"
check grep -q 'azimuth -60' f121/folded_surfaces.svg "the surface view is not named"
check grep -q 'mean curvature A2 (1/length)' f121/folded_surfaces.svg "the surface colour bar has no unit"
check [ "$(grep -c '>1/length<' f121/eigenfunctions.svg)" -eq 12 ] "eigenfunctions: not one colour bar with its unit per panel"

# --dpi: the same figure at twice the resolution is twice as wide (bbox_inches=tight: +-2 px).
expect_exit 0 "dpi 60, png only" -- "$CF" plot s9.h5 -o d60 --dpi 60 --quiet
expect_exit 0 "dpi 120, png only" -- "$CF" plot s9.h5 -o d120 --dpi 120 --quiet
check [ "$(ls d60)" = "$(ls d120)" ] "--dpi changed the file set"
check [ -z "$(ls d60 | grep -v '\.png$')" ] "the default format is not png only"
w60=$(png_width d60/frob.png); w120=$(png_width d120/frob.png)
check [ $((w120 - 2 * w60)) -ge -4 -a $((w120 - 2 * w60)) -le 4 ] "frob.png is $w60 px at 60 dpi and $w120 px at 120 dpi"
# The frob figure is 6.4 in wide before the tight crop, which only trims margins.
check [ "$w60" -ge 300 -a "$w60" -le 400 ] "frob.png at 60 dpi is $w60 px wide, not about 6.4 in x 60"
expect_exit 0 "9 members, svg" -- "$CF" plot s9.h5 -o f9 --format svg --quiet
check grep -q '>a = 0.9, b = 0.9<' f9/frob.svg "9 members: no line per member in the drift plot"
check bash -c "! grep -q '>median<' f9/frob.svg" "9 members: the drift plot drew a band"

expect_exit 2 "unknown format" -- "$CF" plot s9.h5 -o bad --format png,gif
expect_out "gif" "the unknown format named"
expect_exit 2 "repeated format" -- "$CF" plot s9.h5 -o bad --format pdf,pdf
expect_out "pdf" "the repeated format named"
expect_exit 2 "dpi too small" -- "$CF" plot s9.h5 -o bad --dpi 10
expect_out "10" "the bad dpi named"
[ -e bad ] && { echo "FAIL: a refused command made its figure folder"; fail=1; }
finish
