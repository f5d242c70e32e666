#!/usr/bin/env bash
# Unwritable and full output locations. Every writing command (simulate, simulate's checkpoints,
# compare --out/--vtu, analyze, study --out, mesh -o) given
#   - a path under a regular file (ENOTDIR: refused even for root, unlike chmod),
#   - a path in /proc (no regular files can be created there),
#   - a file-size limit (`ulimit -f`, SIGXFSZ ignored so writes fail with EFBIG: a full disk),
# exits 1 (never 3 = internal error, never a signal), names the path in a "cortexfold: error:"
# line, and leaves no output a reader would take as whole: no file at the final path (or one
# that cortexfold refuses) and no temporary "*.tmp-<pid>" files. analyze under the limit leaves
# the file it was editing bit-identical. After the limit is lifted, the same commands succeed.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
TINY_STUDY="$SCRATCH/one_member.toml"

# run_limited KIB CMD...: CMD with a file-size limit of KIB KiB; SIGXFSZ ignored (inherited by
# exec) so the write that crosses the limit fails with EFBIG instead of killing the process.
run_limited() {
  local kib="$1"; shift
  ( trap '' XFSZ; ulimit -f "$kib"; exec "$@" )
}
# expect_io_error DESC PATH -- CMD...: exit 1, an error line naming PATH, nothing whole at PATH.
expect_io_error() {
  local desc="$1" path="$2"; shift 3
  OUT=$("$@" 2>&1); local got=$?
  if [ "$got" -ne 1 ]; then
    echo "FAIL: $desc: exit $got, expected 1"; echo "$OUT" | head -8; fail=1; return
  fi
  if ! grep -q "cortexfold: error:.*$(basename "$path")" <<<"$OUT"; then
    echo "FAIL: $desc: the error does not name $path"; echo "$OUT" | head -8; fail=1; return
  fi
  if [ -e "$path" ]; then
    # Something is there: it must be refused as incomplete.
    if "$CF" analyze "$path" >/dev/null 2>&1 || "$CF" info "$path" >/dev/null 2>&1; then
      echo "FAIL: $desc: $path was left and reads as complete"; fail=1; return
    fi
  fi
  local d; d=$(dirname "$path")
  if [ -d "$d" ] && ls "$d" | grep -q '\.tmp-[0-9]*$'; then
    echo "FAIL: $desc: temporary files left in $d: $(ls "$d" | grep '\.tmp-')"; fail=1; return
  fi
  pass_count=$((pass_count + 1))
}

expect_exit 0 "tiny mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.25 --algorithm delaunay -o ell.mesh
expect_exit 0 "second mesh" -- "$CF" mesh ellipsoid --axes 1,0.75,0.6 --size 0.25 --algorithm delaunay -o ell2.mesh
expect_exit 0 "a result to analyse" -- "$CF" simulate ell.mesh --out run.h5 --steps 40 --snapshot-steps 20 --quiet
[ -f ell.mesh ] && [ -f run.h5 ] || { echo "FAIL: setup"; finish; }
printf '[study]\nname = "one"\n[mesh]\npath = "ell.mesh"\n[grid]\na_values = [1.0]\nb_values = [1.0]\n[snapshots]\nsteps = [20]\n[analysis]\ntextures = ["A1"]\nrender = false\n' > "$TINY_STUDY"

# 1. A path under a regular file (ENOTDIR).
echo "not a folder" > blocker
expect_io_error "simulate --out under a file" blocker/run.h5 -- "$CF" simulate ell.mesh --out blocker/run.h5 --steps 10 --quiet
expect_io_error "simulate --checkpoint under a file" blocker/run.ckpt.h5 -- \
  "$CF" simulate ell.mesh --out ok_unused.h5 --checkpoint blocker/run.ckpt.h5 --steps 10 --quiet
[ -e ok_unused.h5 ] && { echo "FAIL: a result was written although its checkpoint path is unusable"; fail=1; }
expect_io_error "compare --out under a file" blocker/cmp.h5 -- "$CF" compare ell.mesh ell2.mesh --out blocker/cmp.h5
expect_io_error "compare --vtu under a file" blocker/pre_A.vtu -- "$CF" compare ell.mesh ell2.mesh --vtu blocker/pre
expect_io_error "mesh -o under a file" blocker/m.mesh -- "$CF" mesh ellipsoid --axes 1,1,1 --size 0.4 -o blocker/m.mesh
expect_io_error "study --out under a file" blocker/st -- "$CF" study "$TINY_STUDY" --out blocker/st --quiet --no-figures
expect_io_error "study --out folder is a file" blocker -- "$CF" study "$TINY_STUDY" --out blocker --quiet --no-figures

# 2. /proc: the folder exists and root may "write" to it, but no file can be created.
if [ -d /proc/self ] && ! touch /proc/cf_probe 2>/dev/null; then
  P="/proc/cf_unwritable_$$"
  expect_io_error "simulate --out in /proc" "$P.h5" -- "$CF" simulate ell.mesh --out "$P.h5" --steps 10 --quiet
  expect_io_error "mesh -o in /proc" "$P.mesh" -- "$CF" mesh ellipsoid --axes 1,1,1 --size 0.4 -o "$P.mesh"
  expect_io_error "compare --out in /proc" "$P.cmp.h5" -- "$CF" compare ell.mesh ell2.mesh --out "$P.cmp.h5"
  expect_io_error "study --out in /proc" "$P/st" -- "$CF" study "$TINY_STUDY" --out "$P/st" --quiet --no-figures
else
  echo "SKIP part: /proc is absent or writable here"
fi

# 3. A full disk: the file-size limit (KiB) is below what each output needs.
mkdir -p lim
expect_io_error "simulate result beyond ulimit -f" lim/run.h5 -- \
  run_limited 8 "$CF" simulate ell.mesh --out lim/run.h5 --steps 10 --quiet
[ -e lim/run.h5.ckpt.h5 ] && { echo "FAIL: checkpoint left by a run that never checkpointed"; fail=1; }
# Checkpoints every 5 steps: the first checkpoint write fails, the run stops there.
expect_io_error "simulate checkpoint beyond ulimit -f" lim/ck.h5.ckpt.h5 -- \
  run_limited 8 "$CF" simulate ell.mesh --out lim/ck.h5 --steps 40 --checkpoint-every 5 --quiet
[ -e lim/ck.h5 ] && { echo "FAIL: a result was written although the checkpoints failed"; fail=1; }
expect_io_error "compare --out beyond ulimit -f" lim/cmp.h5 -- run_limited 8 "$CF" compare ell.mesh ell2.mesh --out lim/cmp.h5
expect_io_error "mesh -o beyond ulimit -f" lim/m.mesh -- \
  run_limited 4 "$CF" mesh ellipsoid --axes 1,1,1 --size 0.2 --algorithm delaunay -o lim/m.mesh
expect_io_error "mesh -o .vtu beyond ulimit -f" lim/m.vtu -- \
  run_limited 4 "$CF" mesh ellipsoid --axes 1,1,1 --size 0.2 --algorithm delaunay -o lim/m.vtu
# analyze edits a copy: the copy cannot be made within the limit, the original stays as it was.
cp run.h5 lim/run_an.h5 && cp run.h5 run_before.h5
OUT=$(run_limited 8 "$CF" analyze lim/run_an.h5 2>&1); code=$?
if [ $code -ne 1 ] || ! grep -q "cortexfold: error:.*run_an.h5" <<<"$OUT"; then
  echo "FAIL: analyze beyond ulimit -f: exit $code, expected 1 and an error naming the file"; echo "$OUT" | head -5; fail=1
elif ls lim | grep -q '\.tmp-[0-9]*$'; then
  echo "FAIL: analyze beyond ulimit -f left temporary files: $(ls lim)"; fail=1
else
  pass_count=$((pass_count + 1))
fi
cmp -s lim/run_an.h5 run_before.h5 && pass_count=$((pass_count + 1)) || { echo "FAIL: analyze under ulimit changed its input"; fail=1; }
expect_exit 0 "the input of the failed analyze is still complete and analysable" -- "$CF" analyze lim/run_an.h5
# study: the generated/linked mesh is read, the member's result cannot be written.
expect_io_error "study member beyond ulimit -f" lim/st/members/a1.0000_b1.0000.h5 -- \
  run_limited 16 "$CF" study "$TINY_STUDY" --out lim/st --quiet --no-figures
[ -e lim/st/summary.h5 ] && { echo "FAIL: a study summary was written although a member failed"; fail=1; }

# 4. Without the limit the same commands succeed (the failures above were the limit's).
expect_exit 0 "simulate after the limit is lifted" -- "$CF" simulate ell.mesh --out lim/ck.h5 --steps 40 --checkpoint-every 5 --fresh --quiet
expect_exit 0 "study after the limit is lifted" -- "$CF" study "$TINY_STUDY" --out lim/st --quiet --no-figures
[ -f lim/st/summary.h5 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: no summary after the rerun"; fail=1; }
finish
