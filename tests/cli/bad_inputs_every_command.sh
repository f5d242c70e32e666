#!/usr/bin/env bash
# The bad-input corpus (tests/data/bad/MANIFEST.tsv) through the other commands that read
# meshes and surfaces: every surface file given to `compare` and to `mesh from-surface`, every
# tet-mesh file given to `simulate`, exits 1 (never a signal or a hang: `timeout` makes a hang
# exit 124) with the file named and the manifest's fragment. (compare reads A and B with the
# same reader, and the tet files' surfaces through load_tet_mesh, which simulate runs.)
source "$(dirname "$0")/common.sh"
BAD="${CORTEXFOLD_SOURCE_DIR}/tests/data/bad"
GOOD="${CORTEXFOLD_SOURCE_DIR}/tests/data/good/off_comments.off"
cd "$SCRATCH"
n=0
check() {  # file fragment description -- command...
  local file="$1" fragment="$2" desc="$3"; shift 4
  OUT=$(timeout 60 "$@" 2>&1); local code=$?
  if [ "$code" -ne 1 ]; then echo "FAIL: $desc: exit $code, expected 1"; echo "$OUT" | head -5; fail=1; return; fi
  grep -qF -- "$file" <<<"$OUT" || { echo "FAIL: $desc: message does not name the file: $OUT"; fail=1; return; }
  grep -qF -- "$fragment" <<<"$OUT" || { echo "FAIL: $desc: message lacks '$fragment': $OUT"; fail=1; return; }
  pass_count=$((pass_count + 1))
}
while IFS=$'\x1f' read -r file api kind fragment line; do
  case "$file" in ''|'#'*|file) continue ;; esac
  n=$((n + 1))
  f="$BAD/$file"
  if [ "$api" = surface ]; then
    check "$file" "$fragment" "compare A=$file" -- "$CF" compare "$f" "$GOOD"
    check "$file" "$fragment" "mesh from-surface $file" -- "$CF" mesh from-surface "$f" -o out.mesh
  elif [ "$api" = tet ]; then
    check "$file" "$fragment" "simulate $file" -- "$CF" simulate "$f" --steps 1 --out out.h5
  fi  # morph: FreeSurfer morph files, read by `info` only (cli.bad_inputs)
done < <(tr '\t' '\037' < "$BAD/MANIFEST.tsv")
echo "$n corpus files run through compare, mesh from-surface and simulate"
[ "$n" -ge 20 ] || { echo "FAIL: corpus has only $n files"; fail=1; }
[ ! -e out.mesh ] || { echo "FAIL: a refused surface left out.mesh"; fail=1; }
[ ! -e out.h5 ] || { echo "FAIL: a refused mesh left out.h5"; fail=1; }
finish
