#!/usr/bin/env bash
# Damaged result files (tests/data/bad/h5/MANIFEST.tsv, made by make_corpus.py from a fresh
# short run): `cortexfold analyze` exits with the manifest's code (never a signal), names the file,
# the dataset and the expected vs found shape or the declared bytes, and leaves the file as it was.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks h5py"; exit 77; }
H5="${CORTEXFOLD_SOURCE_DIR}/tests/data/bad/h5"
cd "$SCRATCH"
expect_exit 0 "mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o ell.mesh
expect_exit 0 "simulate" -- "$CF" simulate ell.mesh --out good.h5 --steps 2 --quiet
mkdir corpus
$PY "$H5/make_corpus.py" good.h5 corpus || { echo "FAIL: make_corpus.py"; exit 1; }
# An ASan build reserves terabytes of shadow address space (ulimit -v cannot apply) and reports a
# failed operator new itself instead of throwing std::bad_alloc: the vmem cases run in other builds.
asan=0
if ldd "$CF" 2>/dev/null | grep -q libasan; then asan=1; fi
n=0
if ldd "$CF" 2>/dev/null | grep -q libasan; then asan=1; fi
n=0
while IFS=$'\x1f' read -r file want fragment limit; do
  case "$file" in ''|'#'*) continue ;; esac
  n=$((n + 1))
  [ -f "corpus/$file" ] || { echo "FAIL: make_corpus.py did not write $file"; fail=1; continue; }
  cp "corpus/$file" "work_$file"
  if [ "$limit" = vmem ] && [ $asan = 1 ]; then
    echo "SKIP $file: an ASan build cannot run under ulimit -v"; continue
  elif [ "$limit" = vmem ]; then
    OUT=$(ulimit -v 2097152; "$CF" analyze "work_$file" 2>&1); code=$?
  else
    OUT=$("$CF" analyze "work_$file" 2>&1); code=$?
  fi
  if [ "$code" -ne "$want" ]; then
    echo "FAIL: $file: exit $code, expected $want"; echo "$OUT" | tail -5; fail=1; continue
  fi
  grep -qF -- "work_$file" <<<"$OUT" || { echo "FAIL: $file: message does not name the file: $OUT"; fail=1; continue; }
  grep -qF -- "$fragment" <<<"$OUT" || { echo "FAIL: $file: message lacks '$fragment': $OUT"; fail=1; continue; }
  cmp -s "corpus/$file" "work_$file" || { echo "FAIL: $file: analyze changed the damaged file"; fail=1; continue; }
  pass_count=$((pass_count + 1))
done < <(tr '\t' '\037' < "$H5/MANIFEST.tsv")
[ "$n" -ge 5 ] || { echo "FAIL: only $n manifest lines"; fail=1; }
finish
