#!/usr/bin/env bash
# Makes the graded real-brain meshes that studies/dhcp-*.toml and docs/reproduction.md use, from
# the dHCP fetal brain of scripts/fetch-data.sh, with `cortexfold mesh from-surface`:
#
#   bash scripts/make-study-meshes.sh [--fine] [--cortexfold BIN] [--data DIR]
#
#   data/dhcp-graded.mesh       the study mesh: surface edge H(0)/1.5, kept 2 H(0) deep (181 835 tets)
#   data/dhcp-graded-fine.mesh  with --fine: surface edge H(0)/3, the resolution study's finer mesh
#
# Both: the input surface (1 431 vertices, faceted) Loop-subdivided twice and smoothed by 10
# Taubin iterations (enclosed volume -0.99 %), the fine size kept to 4.8 mm (2 H(0)) below the
# surface, growing to 12.9 mm over the next 14 mm. The study mesh uses gmsh's Delaunay 3-D
# algorithm, which gives the same mesh on every run; a study mesh whose SHA-256 differs from the
# one below (another gmsh version) is kept, with a warning: a study on it is valid, but its
# numbers will not equal docs/reproduction.md's to the last digit. The fine mesh (1.04 M tets)
# uses HXT (parallel; Delaunay takes over 10 min at this size), which is not reproducible to the
# bit, so it has no hash to check.
# Exit 0 when the meshes are in place, 1 when meshing failed, 2 for a bad command line.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${CORTEXFOLD_DATA:-$root/data}"
cf=""
fine=0
while [ $# -gt 0 ]; do
  case "$1" in
    --fine) fine=1 ;;
    --cortexfold) [ $# -ge 2 ] || { echo "make-study-meshes: --cortexfold needs a path" >&2; exit 2; }; cf="$2"; shift ;;
    --data) [ $# -ge 2 ] || { echo "make-study-meshes: --data needs a folder" >&2; exit 2; }; data="$2"; shift ;;
    -h | --help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make-study-meshes: unknown argument '$1' (use --fine, --cortexfold BIN, --data DIR)" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$cf" ]; then
  if [ -x "$root/build/release/cortexfold" ]; then cf="$root/build/release/cortexfold"
  elif command -v cortexfold >/dev/null 2>&1; then cf="$(command -v cortexfold)"
  else echo "make-study-meshes: no cortexfold binary: build it (cmake --preset release && cmake --build --preset release --target cortexfold) or pass --cortexfold BIN" >&2; exit 1
  fi
fi
src="$data/dhcp_fetal_brain.mesh"
if [ ! -f "$src" ]; then
  bash "$root/scripts/fetch-data.sh" --dest "$data" || { echo "make-study-meshes: $src is missing and scripts/fetch-data.sh could not get it" >&2; exit 1; }
fi

# name | --cortex-elements | gmsh 3-D algorithm | SHA-256 with Debian 12's gmsh 4.11.1 (- : not reproducible)
MESHES=("dhcp-graded.mesh|1.5|delaunay|405825e79702654d09f9ded49cab18945d53f20f5c2f6fde1d7813d88d3e5a13")
[ "$fine" = 1 ] && MESHES+=("dhcp-graded-fine.mesh|3|hxt|-")
for entry in "${MESHES[@]}"; do
  IFS='|' read -r name n algo want <<<"$entry"
  out="$data/$name"
  if [ -f "$out" ] && { [ "$want" = - ] || [ "$(sha256sum "$out" | cut -d' ' -f1)" = "$want" ]; }; then
    echo "make-study-meshes: $out is in place$([ "$want" = - ] || echo ' (SHA-256 ok)')"
    continue
  fi
  tmp="$out.tmp.$$.mesh"
  echo "make-study-meshes: meshing $name (--cortex-elements $n; about 1 min for the study mesh, 10 for the fine one)"
  if ! "$cf" mesh from-surface "$src" --cortex-elements "$n" --graded --fine-depth 4.8 \
      --core-size 12.9 --grade-width 14 --subdivide 2 --smooth-taubin 10 --algorithm "$algo" \
      -o "$tmp" > "$out.log" 2>&1; then
    rm -f "$tmp"
    echo "make-study-meshes: meshing $name failed; see $out.log" >&2
    exit 1
  fi
  mv -f "$tmp" "$out"
  got="$(sha256sum "$out" | cut -d' ' -f1)"
  if [ "$want" = - ]; then
    echo "make-study-meshes: wrote $out (log $out.log)"
  elif [ "$got" = "$want" ]; then
    echo "make-study-meshes: wrote $out (SHA-256 ok; log $out.log)"
  else
    echo "make-study-meshes: warning: $out has SHA-256 $got, not the documented $want (another gmsh version?); kept" >&2
  fi
done
