#!/usr/bin/env bash
# Every file of the bad-input corpus (tests/data/bad/MANIFEST.tsv) given to `cortexfold info`
# exits 1 (never a signal: exit codes >= 128), names the file (and the line, where the
# manifest gives one), and contains the expected fragment.
source "$(dirname "$0")/common.sh"
BAD="${CORTEXFOLD_SOURCE_DIR}/tests/data/bad"
[ -f "$BAD/MANIFEST.tsv" ] || { echo "FAIL: $BAD/MANIFEST.tsv missing"; exit 1; }
n=0
# Tabs become \x1f first: bash's read merges consecutive tabs (whitespace IFS), which would
# shift the columns after an empty fragment.
while IFS=$'\x1f' read -r file api kind fragment line; do
  case "$file" in ''|'#'*|file) continue ;; esac
  n=$((n + 1))
  OUT=$("$CF" info "$BAD/$file" 2>&1); code=$?
  if [ "$code" -ne 1 ]; then
    echo "FAIL: $file ($kind): exit $code, expected 1"; echo "$OUT" | head -5; fail=1; continue
  fi
  grep -qF -- "$file" <<<"$OUT" || { echo "FAIL: $file: message does not name the file: $OUT"; fail=1; continue; }
  grep -qF -- "$fragment" <<<"$OUT" || { echo "FAIL: $file: message lacks '$fragment': $OUT"; fail=1; continue; }
  if [ -n "${line:-}" ] && [ "$line" != "-" ]; then
    grep -qF -- "$file:$line:" <<<"$OUT" || { echo "FAIL: $file: message does not name line $line: $OUT"; fail=1; continue; }
  fi
  pass_count=$((pass_count + 1))
done < <(tr '\t' '\037' < "$BAD/MANIFEST.tsv")
echo "$n corpus files run through cortexfold info"
[ "$n" -ge 20 ] || { echo "FAIL: corpus has only $n files"; fail=1; }
finish
