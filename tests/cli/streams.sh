#!/usr/bin/env bash
# Issue 16, streams and verbosity: results on stdout, every log line on stderr; -q/--quiet
# (errors only) and -v/--verbose on every command, before or after it; CORTEXFOLD_LOG_LEVEL
# (the flag wins); no colour with NO_COLOR or a non-terminal stderr; -o/--out on every command
# with outputs (old spellings still work); unknown commands and options named with the closest
# one, exit 2; `analyze` and `compare` show the same analysis defaults.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
ESC=$'\033'
# has_log FILE: FILE holds a log line ("[info]", "[warning]", ...)
has_log() { grep -qE '\[(debug|info|warning|error)\]' "$1"; }
check() {  # check DESCRIPTION -- command (true/false)
  local desc="$1"; shift 2
  if "$@"; then pass_count=$((pass_count + 1)); else echo "FAIL: $desc"; fail=1; fi
}

expect_exit 0 "mesh with -o" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o ell.mesh
expect_exit 0 "mesh with --out" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay --out ell2.mesh
expect_exit 0 "mesh with the old --output" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay --output ell3.mesh
check "-o, --out and --output write the same mesh" -- cmp -s ell.mesh ell2.mesh
check "--output as -o" -- cmp -s ell.mesh ell3.mesh

# ---- stdout holds results only.
"$CF" info ell.mesh > info.out 2> info.err; code=$?
check "info exits 0" -- [ $code -eq 0 ]
check "info's description on stdout" -- grep -q '^nodes: ' info.out
check "no log line in info's stdout" -- bash -c "! grep -qE '\[(debug|info|warning|error)\]' info.out"
"$CF" simulate ell.mesh -o r.h5 --steps 60 --snapshot-steps 30 > sim.out 2> sim.err; code=$?
check "simulate -o exits 0" -- [ $code -eq 0 ]
check "simulate's result line on stdout" -- grep -q '^wrote r.h5: 60 steps' sim.out
check "no log line in simulate's stdout" -- bash -c "! grep -qE '\[(debug|info|warning|error)\]' sim.out"
check "simulate's log lines on stderr" -- has_log sim.err
check "simulate's progress on stderr" -- grep -q 'steps/s' sim.err
check "no escape sequence in a log file (stderr not a terminal)" -- bash -c "! grep -q '$ESC' sim.err"

# ---- -q: errors only (a warning too is silenced), before or after the command.
export CORTEXFOLD_TEST_FAIL_DIAGNOSTIC=30  # a failed snapshot diagnostic: a warning, exit 0
"$CF" simulate ell.mesh -o w.h5 --steps 60 --snapshot-steps 30 > w.out 2> w.err
check "the injected failure warns without -q" -- grep -q '\[warning\].*failed diagnostic' w.err
for form in "-q simulate" "simulate -q" "--quiet simulate" "simulate --quiet"; do
  # shellcheck disable=SC2086
  "$CF" ${form/simulate/simulate ell.mesh -o q.h5 --steps 60 --snapshot-steps 30} > q.out 2> q.err; code=$?
  check "'$form' exits 0" -- [ $code -eq 0 ]
  check "'$form': nothing on stderr (no info, warning or progress)" -- [ ! -s q.err ]
done
CORTEXFOLD_LOG_LEVEL=error "$CF" simulate ell.mesh -o e.h5 --steps 60 --snapshot-steps 30 > /dev/null 2> e.err
check "CORTEXFOLD_LOG_LEVEL=error: nothing on stderr" -- [ ! -s e.err ]
CORTEXFOLD_LOG_LEVEL=warning "$CF" simulate ell.mesh -o e2.h5 --steps 60 --snapshot-steps 30 > /dev/null 2> e2.err
check "CORTEXFOLD_LOG_LEVEL=warning: the warning" -- grep -q '\[warning\]' e2.err
check "CORTEXFOLD_LOG_LEVEL=warning: no info line" -- bash -c "! grep -q '\[info\]' e2.err"
unset CORTEXFOLD_TEST_FAIL_DIAGNOSTIC
CORTEXFOLD_LOG_LEVEL=error "$CF" -v mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o v.mesh > v.out 2> v.err
check "the -v flag wins over CORTEXFOLD_LOG_LEVEL=error (gmsh's log shown)" -- grep -qi 'gmsh\|meshing' v.out v.err
"$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o v2.mesh > v2.out 2> v2.err
check "without -v no gmsh log" -- bash -c "! grep -q 'Info    :' v2.out v2.err"
expect_exit 2 "a bad CORTEXFOLD_LOG_LEVEL" -- env CORTEXFOLD_LOG_LEVEL=loud "$CF" info ell.mesh
expect_out "CORTEXFOLD_LOG_LEVEL=loud" "the variable named"
expect_out "error, warning, info or debug" "the accepted levels listed"
expect_exit 2 "-q with -v" -- "$CF" -q -v info ell.mesh

# ---- colour: on a terminal unless NO_COLOR (script(1) gives the command a pseudo-terminal).
if command -v script >/dev/null && script -qec true /dev/null >/dev/null 2>&1; then
  script -qec "'$CF' simulate ell.mesh -o t1.h5 --steps 60" /dev/null > tty.out 2>&1 < /dev/null
  check "colour on a terminal" -- grep -q "$ESC\[" tty.out
  check "the progress line redrawn in place on a terminal" -- grep -q $'\r' tty.out
  NO_COLOR=1 script -qec "'$CF' simulate ell.mesh -o t2.h5 --steps 60" /dev/null > nocolor.out 2>&1 < /dev/null
  check "NO_COLOR: no escape sequence on a terminal" -- bash -c "! grep -q '$ESC' nocolor.out"
  check "NO_COLOR: the log lines still there" -- grep -q '\[info\]' nocolor.out
else
  echo "note: script(1) cannot open a pseudo-terminal here; the terminal checks are skipped"
fi

# ---- the closest command and option.
expect_exit 2 "unknown command" -- "$CF" simulat ell.mesh
expect_out "unknown command 'simulat'; did you mean 'simulate'?" "the closest command suggested"
expect_exit 2 "unknown command after a global flag" -- "$CF" -q anlyze r.h5
expect_out "did you mean 'analyze'?" "the closest command after -q"
expect_exit 2 "unknown option" -- "$CF" simulate ell.mesh -o x.h5 --stesp 10
expect_out "unknown option '--stesp' for 'cortexfold simulate'; did you mean '--steps'?" "the closest option suggested"
expect_exit 2 "unknown option of a nested command" -- "$CF" mesh ellipsoid --axes 1,1,1 --sise 0.3 -o y.mesh
expect_out "did you mean '--size'?" "the closest option of mesh ellipsoid"
expect_exit 2 "no command" -- "$CF"
expect_out "no command given" "a missing command named"
check "no output of a refused command" -- bash -c "[ ! -e x.h5 ] && [ ! -e y.mesh ]"

# ---- -o/--out listed by every command with outputs.
for c in simulate study compare "mesh ellipsoid" "mesh from-surface" plot; do
  # shellcheck disable=SC2086
  "$CF" $c --help > help.txt 2>&1
  check "'$c --help' lists -o,--out" -- grep -qE -- '-o,--out' help.txt
done

# ---- the same analysis defaults in analyze and compare (one table: CompareOptions{}).
default_of() {  # default_of COMMAND OPTION: the [default] CLI11 prints in COMMAND --help
  "$CF" "$1" --help | grep -E -- "^ +$2 " | sed -E 's/^ +//; s/ {2,}.*//' | grep -oE '=[^ ]+$' 
}
for o in --texture --eigenpairs --mass; do
  a=$(default_of analyze $o); c=$(default_of compare $o)
  check "$o: analyze default '$a' = compare default '$c'" -- bash -c "[ -n '$a' ] && [ '$a' = '$c' ]"
done
finish
