#!/usr/bin/env bash
# Issue 16, live progress: `simulate` reports steps, rate (steps/s and tet-steps/s), elapsed and
# ETA, the first line already with a measured rate; `study --jobs 2` sums the steps of its
# running member processes (their <member>.h5.progress status files) and reports intermediate
# progress, 0 < steps < total, before either member finishes; in a log (stderr not a terminal)
# one plain line every --progress-interval seconds, no \r.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
check() {  # check DESCRIPTION -- command
  local desc="$1"; shift 2
  if "$@"; then pass_count=$((pass_count + 1)); else echo "FAIL: $desc"; fail=1; fi
}
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.12 --algorithm delaunay -o ell.mesh

# ---- simulate: every progress line in the log has a measured rate and an ETA.
"$CF" --progress-interval 0.5 simulate ell.mesh -o r.h5 --steps 3000 > sim.out 2> sim.err; code=$?
check "simulate exits 0" -- [ $code -eq 0 ]
grep -E '^simulate: [0-9]+/3000 steps' sim.err > lines.txt
check "progress lines in the log" -- [ -s lines.txt ]
check "no \\r in a log" -- bash -c "! grep -q $'\r' sim.err"
check "steps/s, tet-steps/s, elapsed and ETA on every line" -- bash -c \
  "! grep -vE ' [0-9.e+]+ steps/s  [0-9.e+]+ tet-steps/s  elapsed [0-9.hms]+  ETA ' lines.txt"
check "no line with a zero rate or an unknown ETA after work was done" -- bash -c \
  "! grep -E '  0 steps/s|ETA \?' lines.txt"
check "the last line reports all 3000 steps" -- bash -c "tail -1 lines.txt | grep -q '3000/3000 steps (100%)'"

# ---- study: two members as two processes, the progress summed from their status files.
printf '[study]\nname = "prog"\n[mesh]\npath = "%s"\n[grid]\na_values = [1.0, 1.05]\nb_values = [1.0]\n[snapshots]\nsteps = [3000]\n[analysis]\ntextures = ["A1"]\nrender = false\n' \
  "$SCRATCH/ell.mesh" > s.toml
"$CF" --progress-interval 1 study s.toml -o st --jobs 2 --no-figures > st.out 2> st.err; code=$?
check "study exits 0" -- [ $code -eq 0 ]
total=$((2 * 3000))
first_done=$(grep -n 'finished; ' st.err | head -1 | cut -d: -f1)
check "the parent logs each member's end" -- [ -n "$first_done" ]
# Progress lines before the first member ended, with 0 < steps < total.
mid=$(head -n "$((${first_done:-1} - 1))" st.err | grep -E "^study: [0-9]+/$total steps" |
  awk -v t=$total '{ split($2, a, "/"); if (a[1] > 0 && a[1] < t) n++ } END { print n + 0 }')
check "intermediate study progress (0 < steps < $total) before either member finished (got $mid lines)" -- [ "$mid" -ge 1 ]
check "the study line names tet-steps/s and the running members" -- grep -qE "^study: .* tet-steps/s .* 2 running" st.err
check "the member processes draw no progress of their own" -- bash -c "! grep -q '^member ' st.err"
check "the final study line" -- grep -q "^study: $total/$total steps (100%)" st.err
check "no status file left" -- bash -c "! ls st/members/*.progress 2>/dev/null | grep -q ."
finish
