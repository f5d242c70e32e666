#!/usr/bin/env bash
# A/B timing of two (or more) bench_solver binaries on a shared machine: runs them in turn,
# REPS rounds of SECONDS each, and prints per binary the best and median rate and the smallest
# ns per tet-step of every phase (the least disturbed run). Interleaving is what makes the
# comparison fair here: the machine's speed drifts by up to 2x between runs seconds apart.
#   bash scripts/bench-ab.sh [--size 1e5] [--threads 1] [--reps 8] [--seconds 0.5] OLD/bench_solver NEW/bench_solver
set -euo pipefail
size=1e5 threads=1 reps=8 seconds=0.5
while [ $# -gt 0 ]; do
  case "$1" in
    --size) size=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    -*) echo "bench-ab: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 2 ]; then echo "bench-ab: give two or more bench_solver binaries" >&2; exit 2; fi
for r in $(seq "$reps"); do
  for b in "$@"; do
    "$b" --grid --sizes "$size" --threads "$threads" --variants block --seconds "$seconds" | grep '^PERFORMANCE' |
      sed "s|^PERFORMANCE|$b|"
  done
done | /usr/bin/python3 -c '
import collections, re, sys
rates = collections.defaultdict(list)
ns = collections.defaultdict(dict)
for line in sys.stdin:
    b = line.split()[0]
    d = dict(re.findall(r"(\w+)=([0-9.e+-]+)%?", line))
    r = float(d["tet_steps_per_s"])
    rates[b].append(r)
    for k in ("volumes", "nodal", "forces", "contact", "update", "rebuild"):
        v = float(d[k]) / 100 / r * 1e9
        ns[b][k] = min(ns[b].get(k, v), v)
for b, rs in rates.items():
    rs.sort()
    print("%-40s best %6.2f M  median %6.2f M  ns/tet-step: %s" % (b, rs[-1] / 1e6, rs[len(rs) // 2] / 1e6,
          " ".join("%s %.2f" % kv for kv in ns[b].items())))
'
