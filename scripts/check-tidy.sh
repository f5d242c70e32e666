#!/usr/bin/env bash
# clang-tidy with the project's naming rules (.clang-tidy: readability-identifier-naming only)
# on the C++ sources a change touched. Part of scripts/test.sh (stage "tidy", after the release
# build, whose compile_commands.json it reads).
#
#   bash scripts/check-tidy.sh            the .cpp files changed by the commits of the last 12 hours
#                                          before HEAD's commit (one submission), plus any
#                                          uncommitted change; headers are checked through the
#                                          translation units that include them (HeaderFilterRegex)
#   bash scripts/check-tidy.sh REV        the .cpp files changed since REV
#   bash scripts/check-tidy.sh --all      every project .cpp (about 6 s of CPU per file)
#
# Why "changed files": clang-tidy parses every translation unit with Eigen and the HDF5/gmsh
# headers, ~6 s each; the whole tree would add ~10 min to CI, over its 30-minute budget.
set -euo pipefail
cd "$(dirname "$0")/.."
db=build/release
tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
if [ -z "$tidy" ]; then
  echo "check-tidy: clang-tidy not found: install Debian's clang-tidy (scripts/install-deps.sh)" >&2
  exit 1
fi
if [ ! -f "$db/compile_commands.json" ]; then
  echo "check-tidy: $db/compile_commands.json missing: build the release preset first (scripts/setup.sh)" >&2
  exit 1
fi
pattern='^(kernels|host|bench|tests)/.*\.cpp$'
if [ "${1:-}" = "--all" ]; then
  mapfile -t files < <(git ls-files | grep -E "$pattern")
else
  base="${1:-}"
  if [ -z "$base" ]; then
    since=$(($(git log -1 --format=%ct HEAD) - 12 * 3600))
    base=$(git rev-list -1 --before="$since" HEAD || true)
  fi
  if [ -n "$base" ]; then
    mapfile -t files < <({ git diff --name-only --diff-filter=d "$base" HEAD; git diff --name-only --diff-filter=d HEAD; } |
      sort -u | grep -E "$pattern" || true)
  else  # history shorter than the window: everything
    mapfile -t files < <(git ls-files | grep -E "$pattern")
  fi
fi
# tests/fuzz is built only by the clang fuzz preset and tests/install/downstream by its own project
# against an installed tree: neither is in the release compile database
mapfile -t files < <(printf '%s\n' "${files[@]}" | grep -v '^tests/fuzz/' | grep -v '^tests/install/' | grep -v '^$' || true)
if [ ${#files[@]} -eq 0 ]; then
  echo "check-tidy: no changed C++ sources to check"
  exit 0
fi
jobs=$(nproc 2>/dev/null || echo 2)
fail=0
log=$(mktemp)
# GCC-only warning flags in the compile database are unknown to clang: not a finding.
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -n 4 "$tidy" -p "$db" --quiet \
  --extra-arg=-Wno-unknown-warning-option >"$log" 2>&1 || fail=1
if [ $fail -ne 0 ] || grep -q 'readability-identifier-naming' "$log"; then
  grep -E 'error:|warning:' "$log" | sort -u >&2 || cat "$log" >&2
  echo "check-tidy: naming rules of .clang-tidy broken in the files above" >&2
  rm -f "$log"
  exit 1
fi
rm -f "$log"
echo "check-tidy: ${#files[@]} changed source(s) follow the naming rules ($("$tidy" --version | grep -m1 version))"
