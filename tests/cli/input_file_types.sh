#!/usr/bin/env bash
# Inputs that are not regular files are refused before they are opened, by every command
# that reads a file, with the path named and exit 1: a FIFO (which would block the open or the
# read forever: `timeout` turns a regression into exit 124 instead of a hang), a directory,
# and the character devices /dev/zero and /dev/urandom (no size, never end).
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
GOOD_MESH="${CORTEXFOLD_SOURCE_DIR}/tests/data/good/netgen_blank_lines.mesh"
GOOD_SURF="${CORTEXFOLD_SOURCE_DIR}/tests/data/good/off_comments.off"
mkfifo pipe.mesh pipe.off pipe.toml pipe.h5
mkdir dir.mesh dir.off dir.toml dir.h5
# Exit 1; exit 2 is accepted where the command line parser (CLI11's ExistingFile) already
# refuses a directory given for a file positional.
run() {  # path regex description -- command...
  local path="$1" fragment="$2" desc="$3"; shift 4
  OUT=$(timeout 20 "$@" </dev/null 2>&1); local code=$?
  if [ "$code" -ne 1 ] && ! { [ "$code" -eq 2 ] && grep -q "File is actually a directory" <<<"$OUT"; }; then
    echo "FAIL: $desc: exit $code, expected 1"; echo "$OUT" | head -5; fail=1; return
  fi
  grep -qF -- "$path" <<<"$OUT" || { echo "FAIL: $desc: message does not name $path: $OUT"; fail=1; return; }
  grep -qE -- "$fragment" <<<"$OUT" || { echo "FAIL: $desc: message lacks /$fragment/: $OUT"; fail=1; return; }
  pass_count=$((pass_count + 1))
}
for kind in pipe dir; do
  what="a FIFO \(named pipe\)"; [ "$kind" = dir ] && what="directory|folder"
  run $kind.mesh "$what" "info $kind.mesh" -- "$CF" info $kind.mesh
  run $kind.off "$what" "info $kind.off" -- "$CF" info $kind.off
  run $kind.off "$what" "compare A=$kind.off" -- "$CF" compare $kind.off "$GOOD_SURF"
  run $kind.off "$what" "compare B=$kind.off" -- "$CF" compare "$GOOD_SURF" $kind.off
  run $kind.off "$what" "mesh from-surface $kind.off" -- "$CF" mesh from-surface $kind.off -o out.mesh
  run $kind.mesh "$what" "simulate $kind.mesh" -- "$CF" simulate $kind.mesh --steps 1 --out out.h5
  run $kind.toml "$what" "simulate --config $kind.toml" -- "$CF" simulate "$GOOD_MESH" --config $kind.toml --steps 1 --out out.h5
  run $kind.toml "$what" "study $kind.toml" -- "$CF" study $kind.toml --out study_out
  run $kind.h5 "$what" "analyze $kind.h5" -- "$CF" analyze $kind.h5
done
for dev in /dev/zero /dev/urandom; do
  run $dev "a character device" "info $dev" -- "$CF" info $dev
  run $dev "a character device" "compare $dev" -- "$CF" compare $dev "$GOOD_SURF"
  run $dev "a character device" "simulate --config $dev" -- "$CF" simulate "$GOOD_MESH" --config $dev --steps 1 --out out.h5
  run $dev "a character device" "study $dev" -- "$CF" study $dev --out study_out
done
# With the suffix a reader expects, a device is still refused by type (not "empty").
ln -s /dev/zero zero.stl
run zero.stl "a character device" "info zero.stl -> /dev/zero" -- "$CF" info zero.stl
[ ! -e out.mesh ] && [ ! -e out.h5 ] || { echo "FAIL: a refused input left an output file"; fail=1; }
finish
