#!/usr/bin/env bash
# The whole bad-input corpus runs under ASan + UBSan in CI (scripts/test.sh stage asan runs
# `ctest --preset asan`): every corpus test is registered with the fast label, and the asan test
# preset's filter (CMakePresets.json: label and name exclusions) leaves each of them in.
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
BIN="${CORTEXFOLD_BINARY_DIR:?}"
corpus_tests="BadCorpus.EveryFileIsListedAndTheCorpusIsLarge BadCorpus.EveryFileIsRefusedWithItsKindFileLineAndFragment
cli.bad_inputs cli.bad_inputs_every_command cli.bad_configs cli.bad_results cli.input_file_types
cli.decompression_bomb cli.output_paths cli.run_guards cli.fuzz_seeds"
read -r label_ex name_ex < <($PY - "$CORTEXFOLD_SOURCE_DIR/CMakePresets.json" <<'PYEOF'
import json, sys
p = next(t for t in json.load(open(sys.argv[1]))["testPresets"] if t["name"] == "asan")
ex = p.get("filter", {}).get("exclude", {})
inc = p.get("filter", {}).get("include", {})
assert not inc, f"the asan preset has an include filter {inc}: corpus coverage must be rechecked"
print(ex.get("label", "^$"), ex.get("name", "^$"))
PYEOF
) || { echo "FAIL: cannot read the asan test preset"; exit 1; }
echo "asan preset excludes label '$label_ex', names '$name_ex'"
# The tests the asan preset runs, from this build's registry (the same CMake test list).
ctest --test-dir "$BIN" -N -L fast -LE "$label_ex" -E "$name_ex" > "$SCRATCH/asan_tests.txt"
for t in $corpus_tests; do
  if grep -qE "Test +#[0-9]+: ${t//./\\.}\$" "$SCRATCH/asan_tests.txt"; then
    pass_count=$((pass_count + 1))
  else
    echo "FAIL: corpus test $t is not run by the asan preset (not labelled fast, or excluded)"; fail=1
  fi
done
finish
