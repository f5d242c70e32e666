#!/usr/bin/env bash
# `cmake --install` of a built tree into a fresh prefix, then, using only that prefix:
#   1. the layout (binary, every scripts/plot_*.py, the CMake package, the pkg-config files,
#      headers whose every #include "..." resolves inside include/cortexfold);
#   2. tests/install/downstream configured with find_package(cortexfold) (CMAKE_PREFIX_PATH =
#      the prefix), built and run: the kernels API (the elastic energy of one stretched tet
#      against its closed form) and the host libraries (mesh I/O, quality, HDF5);
#   3. the same two programs compiled by hand from `pkg-config --cflags --libs`;
#   4. the installed `cortexfold plot` making figures with no source tree, no
#      $CORTEXFOLD_DATA_DIR / $CORTEXFOLD_PLOT_SCRIPT, from the prefix and from the prefix moved
#      elsewhere (the script is found relative to /proc/self/exe); the binary alone, away from
#      its share/ folder, refuses with the places it tried, and finds the script through
#      $CORTEXFOLD_DATA_DIR.
# The prefix is under /tmp, outside the build folder: a binary inside the build folder may fall
# back to the source tree (host/study/figures.hpp), an installed one must not.
# Usage: run.sh BUILD_DIR CMAKE_COMMAND CXX_COMPILER GENERATOR [CXX_FLAGS [LINKER_FLAGS]]
# (the build's CMAKE_CXX_FLAGS and CMAKE_EXE_LINKER_FLAGS, e.g. -fsanitize=... of the asan
# preset, whose static libraries cannot link without the sanitizer runtime).
set -u
BUILD="$1" CMAKE="$2" CXX="$3" GEN="$4" CXXFLAGS_BUILD="${5:-}" LDFLAGS_BUILD="${6:-}"
read -r -a EXTRA_FLAGS <<<"$CXXFLAGS_BUILD $LDFLAGS_BUILD"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
PY=/usr/bin/python3
fail=0
pass_count=0
check() {
  local desc="${*: -1}"
  if "${@:1:$#-1}"; then pass_count=$((pass_count + 1)); else echo "FAIL: $desc"; fail=1; fi
}
check_not() {  # COMMAND... DESCRIPTION(last): the command must fail (a `!` cannot be passed to check)
  local desc="${*: -1}"
  if "${@:1:$#-1}"; then echo "FAIL: $desc"; fail=1; else pass_count=$((pass_count + 1)); fi
}
run() {  # DESCRIPTION -- command...: must exit 0 (output shown on failure)
  local desc="$1"; shift 2
  OUT=$("$@" 2>&1); local rc=$?
  if [ $rc -ne 0 ]; then echo "FAIL: $desc: exit $rc"; echo "$OUT" | tail -30; fail=1; return 1; fi
  pass_count=$((pass_count + 1))
}
T=$(mktemp -d /tmp/cortexfold-install-test.XXXXXX)
trap 'rm -rf "$T"' EXIT
P="$T/prefix"

run "cmake --install" -- "$CMAKE" --install "$BUILD" --prefix "$P" || { echo "$pass_count checks passed"; exit 1; }
LIBDIR=$(cd "$P" && ls -d lib*/cmake/cortexfold | head -1); LIBDIR=${LIBDIR%/cmake/cortexfold}
for f in bin/cortexfold share/cortexfold/plot_study.py share/cortexfold/studies/paper.toml \
         "$LIBDIR"/cmake/cortexfold/cortexfoldConfig.cmake "$LIBDIR"/cmake/cortexfold/cortexfoldConfigVersion.cmake \
         "$LIBDIR"/cmake/cortexfold/cortexfoldTargets.cmake "$LIBDIR"/pkgconfig/cortexfold.pc \
         "$LIBDIR"/pkgconfig/cortexfold-kernels.pc include/cortexfold/kernels/solver.hpp \
         include/cortexfold/kernels/elem_kernels.inl include/cortexfold/host/study/study.hpp \
         include/cortexfold/cortexfold/version.hpp; do
  check [ -f "$P/$f" ] "installed tree lacks $f"
done
for s in "$SRC"/scripts/plot_*.py; do
  check cmp -s "$s" "$P/share/cortexfold/$(basename "$s")" "scripts/$(basename "$s") is not installed as share/cortexfold/$(basename "$s")"
done
for lib in kernels core mesh io gen output analysis sim study; do
  check [ -f "$P/$LIBDIR/libcortexfold_$lib.a" ] "libcortexfold_$lib.a not installed"
done
check [ ! -e "$P/include/cortexfold/host/cli" ] "the CLI's private headers were installed"
# Every quoted include of an installed header resolves inside the installed include folder.
missing=$(cd "$P/include/cortexfold" && grep -rhoE '^#include "[^"]+"' . | sed 's/#include "//; s/"$//' | sort -u |
          while read -r h; do [ -f "$h" ] || echo "$h"; done)
check [ -z "$missing" ] "installed headers include files that are not installed: $missing"
check_not grep -rq "$SRC\|$BUILD" "$P/$LIBDIR/cmake/cortexfold" "the CMake package names the source or build folder"

# 2. find_package(cortexfold)
D="$T/downstream-build"
run "configure the downstream project" -- "$CMAKE" -S "$SRC/tests/install/downstream" -B "$D" -G "$GEN" \
  -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_CXX_FLAGS="$CXXFLAGS_BUILD" -DCMAKE_EXE_LINKER_FLAGS="$LDFLAGS_BUILD"
run "build the downstream project" -- "$CMAKE" --build "$D" -j2
run "one_tet_energy (CMake package)" -- "$D/one_tet_energy"
check grep -q "elastic energy 0.00" <<<"$OUT" "one_tet_energy printed: $OUT"
mkdir -p "$T/work"
run "host_roundtrip (CMake package)" -- "$D/host_roundtrip" "$T/work"
check grep -q "min dihedral 70.528779 deg, radius ratio 1.000000" <<<"$OUT" "host_roundtrip printed: $OUT"

# 3. pkg-config
export PKG_CONFIG_PATH="$P/$LIBDIR/pkgconfig"
run "pkg-config cortexfold-kernels" -- pkg-config --cflags --libs cortexfold-kernels
check grep -q -- "-I$P/$LIBDIR/pkgconfig/../../include/cortexfold\|-I$P/include/cortexfold" <<<"$OUT" "pkg-config include flag: $OUT"
# shellcheck disable=SC2046
run "compile one_tet_energy with pkg-config" -- "$CXX" -std=c++20 -O2 "${EXTRA_FLAGS[@]}" -o "$T/one_tet_pc" \
  "$SRC/tests/install/downstream/one_tet_energy.cpp" $(pkg-config --cflags --libs cortexfold-kernels)
run "one_tet_energy (pkg-config)" -- "$T/one_tet_pc"
# shellcheck disable=SC2046
run "compile host_roundtrip with pkg-config" -- "$CXX" -std=c++20 -O2 "${EXTRA_FLAGS[@]}" -o "$T/host_pc" \
  "$SRC/tests/install/downstream/host_roundtrip.cpp" $(pkg-config --cflags --libs cortexfold)
mkdir -p "$T/work_pc"
run "host_roundtrip (pkg-config)" -- "$T/host_pc" "$T/work_pc"

# 4. the installed binary's figures
if $PY -c "import h5py, matplotlib" 2>/dev/null; then
  $PY "$SRC/tests/cli/plot_synthetic_summary.py" "$T/s.h5" --na 2 --nb 2
  clean=(env -u CORTEXFOLD_DATA_DIR -u CORTEXFOLD_PLOT_SCRIPT -u CORTEXFOLD_SOURCE_DIR)
  run "installed cortexfold plot" -- "${clean[@]}" "$P/bin/cortexfold" -v plot "$T/s.h5" -o "$T/fig1" --dpi 50
  check grep -qF "figures: /usr/bin/python3 '$P/share/cortexfold/plot_study.py'" <<<"$OUT" \
    "the installed binary did not run its installed script: $(grep 'figures:' <<<"$OUT")"
  check [ -s "$T/fig1/frob.png" ] "the installed binary made no frob.png"
  mv "$P" "$T/moved"
  run "moved prefix: cortexfold plot" -- "${clean[@]}" "$T/moved/bin/cortexfold" -v plot "$T/s.h5" -o "$T/fig2" --dpi 50
  check grep -qF "'$T/moved/share/cortexfold/plot_study.py'" <<<"$OUT" "the moved prefix's script was not run"
  check [ -s "$T/fig2/frob.png" ] "the moved prefix made no frob.png"
  mkdir -p "$T/lonely"
  cp "$T/moved/bin/cortexfold" "$T/lonely/cortexfold"
  OUT=$("${clean[@]}" "$T/lonely/cortexfold" plot "$T/s.h5" -o "$T/fig3" 2>&1); rc=$?
  check [ $rc -eq 1 ] "a binary without share/ and no CORTEXFOLD_DATA_DIR: exit $rc, expected 1 ($OUT)"
  check grep -qF "$T/share/cortexfold/plot_study.py" <<<"$OUT" "the refusal does not list the installed place: $OUT"
  check_not grep -qF "$SRC/scripts" <<<"$OUT" "a binary outside its build folder looked in the source tree: $OUT"
  run "CORTEXFOLD_DATA_DIR for a binary without share/" -- env -u CORTEXFOLD_PLOT_SCRIPT \
    CORTEXFOLD_DATA_DIR="$T/moved/share/cortexfold" "$T/lonely/cortexfold" plot "$T/s.h5" -o "$T/fig4" --dpi 50 --quiet
  check [ -s "$T/fig4/frob.png" ] "CORTEXFOLD_DATA_DIR: no frob.png"
else
  echo "note: /usr/bin/python3 lacks h5py/matplotlib: the installed-figures checks are skipped"
fi
echo "$pass_count checks passed"
exit $fail
