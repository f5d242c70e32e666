#!/usr/bin/env bash
# Issue 12 (5) for the commands besides simulate/analyze: `mesh -o`, `compare --out/--vtu/--gifti`
# and `study --out` check every output before any work: a device node, a FIFO, a folder (a file
# for study), an input, another output: exit 2 naming the option, nothing replaced; a missing or
# unwritable folder, or a regular file as study's folder (as tests/cli/unwritable.sh): exit 1. And (4) thread counts: `mesh --threads` and `study --jobs` beyond
# max(256, 4 x hardware threads) are usage errors (exit 2) naming the option; `compare
# --smooth-time` nan, inf or negative is refused (exit 2), not replaced by the default.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o ell.mesh
cp ell.mesh ell_before.mesh
mkfifo fifo_out
mkdir dir_out
touch plain_file
have_dev=0
if mknod dev_out c 1 3 2>/dev/null; then have_dev=1; else echo "SKIP part: mknod not permitted here"; fi
untouched() {  # the special files and the input mesh are as they were
  [ -p fifo_out ] && [ -d dir_out ] && cmp -s ell.mesh ell_before.mesh && { [ $have_dev = 0 ] || [ -c dev_out ]; } &&
    pass_count=$((pass_count + 1)) || { echo "FAIL: $1: an input or a special file changed"; fail=1; }
}
ELL=("$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay)

# ---- mesh -o
expect_exit 2 "mesh -o a folder" -- "${ELL[@]}" -o dir_out --format netgen
expect_out "-o dir_out is a folder" "folder named"
expect_exit 2 "mesh -o a FIFO" -- timeout 60 "${ELL[@]}" -o fifo_out --format netgen
expect_out "-o fifo_out is a FIFO" "FIFO named"
if [ $have_dev = 1 ]; then
  expect_exit 2 "mesh -o a device" -- "${ELL[@]}" -o dev_out --format netgen
  expect_out "is a character device" "device named"
fi
expect_exit 2 "mesh from-surface -o its own input" -- "$CF" mesh from-surface ell.mesh -o ell.mesh
expect_out "-o ell.mesh is the input surface ell.mesh" "input collision named"
expect_exit 2 "mesh from-surface -o its input by another name" -- "$CF" mesh from-surface ell.mesh -o ./x/../ell.mesh
expect_exit 1 "mesh -o in a missing folder" -- "${ELL[@]}" -o no/such/out.mesh
expect_out "does not exist" "missing folder named"
[ -e no ] && { echo "FAIL: a refused mesh created no/"; fail=1; }
untouched "mesh"

# ---- compare --out / --vtu / --gifti (refused before either surface is read)
CMP=("$CF" compare ell.mesh ell_before.mesh)
expect_exit 2 "compare --out the input A" -- "${CMP[@]}" --out ell.mesh
expect_out "--out ell.mesh is the input A ell.mesh" "input A named"
expect_exit 2 "compare --out the input B" -- "${CMP[@]}" --out ell_before.mesh
expect_out "is the input B" "input B named"
expect_exit 2 "compare --out a folder" -- "${CMP[@]}" --out dir_out
expect_out "--out dir_out is a folder" "folder named"
expect_exit 2 "compare --out a FIFO" -- timeout 60 "${CMP[@]}" --out fifo_out
expect_out "is a FIFO" "FIFO named"
if [ $have_dev = 1 ]; then
  expect_exit 2 "compare --out a device" -- "${CMP[@]}" --out dev_out
  ln -s dev_out dev_B.vtu
  expect_exit 2 "compare --vtu: PREFIX_B.vtu links to a device" -- "${CMP[@]}" --vtu dev
  expect_out "--vtu dev_B.vtu is a character device" "the side's file named"
  ln -s dev_out devg_A.func.gii
  expect_exit 2 "compare --gifti: PREFIX_A.func.gii links to a device" -- "${CMP[@]}" --gifti devg
  expect_out "--gifti devg_A.func.gii is a character device" "gifti file named"
fi
mkdir v_A.vtu
expect_exit 2 "compare --vtu: PREFIX_A.vtu is a folder" -- "${CMP[@]}" --vtu v
expect_out "--vtu v_A.vtu is a folder" "folder named"
expect_exit 2 "compare --out equal to a --vtu file" -- "${CMP[@]}" --out w_A.vtu --vtu w
expect_out "--vtu w_A.vtu is also --out w_A.vtu" "output collision named"
cp ell.mesh e_A.vtu
expect_exit 2 "compare: PREFIX_A.vtu is the input A" -- "$CF" compare e_A.vtu ell_before.mesh --vtu e
expect_out "is the input A" "input collision through the prefix"
expect_exit 1 "compare --out in a missing folder" -- "${CMP[@]}" --out no/such/c.h5
expect_out "does not exist" "missing folder named"
[ -e w_A.vtu ] && { echo "FAIL: a refused compare wrote w_A.vtu"; fail=1; }
untouched "compare"

# ---- compare --smooth-time: a given value is used or refused, never replaced by the default
for v in nan -1 inf -0.5; do
  expect_exit 2 "compare --smooth-time $v" -- "${CMP[@]}" --smooth-time "$v"
  expect_out "--smooth-time $v: the smoothing time must be a finite length^2 >= 0" "value named"
done

# ---- study --out (a folder; checked before any member runs)
printf '[study]\nname = "t"\n[mesh]\npath = "ell.mesh"\n' > s.toml
expect_exit 1 "study --out a regular file" -- "$CF" study --out plain_file --quiet --no-figures
expect_out "--out plain_file is a file, not a folder" "file named"
expect_exit 2 "study --out its config" -- "$CF" study s.toml --out s.toml --quiet --no-figures
expect_out "--out s.toml is the input config s.toml" "config collision named"
expect_exit 2 "study --out a FIFO" -- timeout 60 "$CF" study --out fifo_out --quiet --no-figures
expect_out "--out fifo_out is a FIFO" "FIFO named"
if [ $have_dev = 1 ]; then
  expect_exit 2 "study --out a device" -- "$CF" study --out dev_out --quiet --no-figures
  expect_out "is a character device, not a folder" "device named"
fi
expect_exit 1 "study --out below a file" -- "$CF" study --out plain_file/sub --quiet --no-figures
expect_out "is not a folder, so the output folder cannot be created there" "the blocking file named"
printf '[study]\nout = "plain_file"\n[mesh]\npath = "ell.mesh"\n' > out_file.toml
expect_exit 1 "study: [study] out a file" -- "$CF" study out_file.toml --quiet --no-figures
expect_out "[study] out plain_file is a file" "the config key named"
# A read-only folder (root may write everywhere: then as the user nobody, when su allows it).
mkdir ro && chmod 555 ro
cp ell.mesh ro/ell.mesh
expect_exit 0 "a result to analyse" -- "$CF" simulate ell.mesh --out ro_run.h5 --steps 2 --quiet
cp ro_run.h5 ro/run.h5
as_user=()
if [ "$(id -u)" = 0 ]; then
  if su nobody -s /bin/sh -c "test -x '$CF'" 2>/dev/null; then as_user=(su nobody -s /bin/sh -c); else as_user=(none); fi
fi
if [ "${as_user[0]:-}" = none ]; then
  echo "SKIP part: root, and su nobody is not available"
else
  run_ro() { if [ ${#as_user[@]} -gt 0 ]; then "${as_user[@]}" "$*"; else sh -c "$*"; fi; }
  expect_exit 1 "study --out in a read-only folder" -- run_ro "'$CF' study --out ro/s --quiet --no-figures"
  expect_out "is not writable" "read-only folder named"
  expect_exit 1 "mesh -o in a read-only folder" -- run_ro "'$CF' mesh from-surface ro/ell.mesh -o ro/out.mesh"
  expect_out "-o ro/out.mesh: the folder 'ro' is not writable" "folder and option named"
  expect_exit 1 "analyze a file in a read-only folder" -- run_ro "'$CF' analyze ro/run.h5"
  expect_out "copy the file to a writable folder and analyse the copy" "analyze's own remedy"
  grep -qF -- "--out" <<<"$OUT" && { echo "FAIL: analyze names an --out it does not have: $OUT"; fail=1; }
  [ -e ro/s ] || [ -e ro/out.mesh ] && { echo "FAIL: a refused command wrote into ro/"; fail=1; }
  cmp -s ro/run.h5 ro_run.h5 && pass_count=$((pass_count + 1)) || { echo "FAIL: analyze changed ro/run.h5"; fail=1; }
fi
[ -s plain_file ] && { echo "FAIL: plain_file changed"; fail=1; }
untouched "study"

# ---- thread counts
max=$(( $(getconf _NPROCESSORS_ONLN) * 4 )); [ $max -lt 256 ] && max=256
expect_exit 2 "mesh --threads 10000" -- "${ELL[@]}" -o t.mesh --threads 10000
expect_out "--threads 10000: must be 0" "option and value named"
expect_out "or 1..$max" "the bound named"
expect_exit 2 "mesh --threads max+1" -- "${ELL[@]}" -o t.mesh --threads $((max + 1))
expect_exit 2 "mesh --threads -1" -- "${ELL[@]}" -o t.mesh --threads -1
expect_exit 2 "mesh from-surface --threads 10000" -- "$CF" mesh from-surface ell.mesh -o t.mesh --threads 10000
expect_out "--threads 10000" "from-surface names the option"
[ -e t.mesh ] && { echo "FAIL: a refused mesh wrote t.mesh"; fail=1; }
expect_exit 0 "mesh --threads 2" -- "${ELL[@]}" -o t2.mesh --threads 2
expect_exit 2 "study --jobs 100000" -- "$CF" study --out jobs_out --jobs 100000 --quiet --no-figures
expect_out "--jobs 100000: must be 0" "--jobs named"
[ -e jobs_out ] && { echo "FAIL: a refused study created its folder"; fail=1; }
finish
