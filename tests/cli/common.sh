# Sourced by tests/cli/*.sh. $1 of the test script is the cortexfold binary.
set -u
CF="$1"
fail=0
pass_count=0
SCRATCH="${CORTEXFOLD_BINARY_DIR:-/tmp}/test-scratch/cli-$(basename "$0" .sh)"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
SHARED_DATA="${CORTEXFOLD_SHARED_DIR:-/nonexistent}/data"
# Else the folder scripts/fetch-data.sh fills with the same files.
[ -d "$SHARED_DATA" ] || SHARED_DATA="${CORTEXFOLD_DATA:-${CORTEXFOLD_SOURCE_DIR:-/nonexistent}/data}"

# expect_exit CODE DESCRIPTION -- command...   (stdout+stderr captured in $OUT)
expect_exit() {
  local want="$1" desc="$2"; shift 3
  OUT=$("$@" 2>&1); local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $desc: exit $got, expected $want"; echo "$OUT" | head -20; fail=1
  else
    pass_count=$((pass_count + 1))
  fi
}
# expect_out FRAGMENT DESCRIPTION: $OUT contains FRAGMENT
expect_out() {
  if ! grep -qF -- "$1" <<<"$OUT"; then
    echo "FAIL: $2: output lacks '$1'"; echo "$OUT" | head -20; fail=1
  else
    pass_count=$((pass_count + 1))
  fi
}
finish() {
  echo "$pass_count checks passed"
  exit $fail
}
