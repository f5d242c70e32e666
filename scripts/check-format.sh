#!/usr/bin/env bash
# Fails when a C++ source differs from what clang-format (.clang-format at the top level, Debian
# 12's clang-format 14) makes of it; `bash scripts/check-format.sh --fix` rewrites them instead.
# Part of scripts/test.sh (stage "format", first: it takes seconds).
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$cf" ]; then
  echo "check-format: clang-format not found: install Debian's clang-format (scripts/install-deps.sh)" >&2
  exit 1
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.inl' '*.h')
else
  mapfile -t files < <(find kernels host tests bench -name '*.cpp' -o -name '*.hpp' -o -name '*.inl' -o -name '*.h')
fi
if [ "${1:-}" = "--fix" ]; then
  "$cf" -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$cf" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} file(s) are not clang-formatted (run: bash scripts/check-format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files clang-formatted ($("$cf" --version | head -1))"
