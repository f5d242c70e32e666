#!/usr/bin/env bash
# The up-front memory estimate (docs/configuration.md, "Memory check"): `simulate` and `study`
# log it before stepping; a run whose estimate exceeds the limit (--memory-limit, else
# CORTEXFOLD_MEMORY_LIMIT, else the available memory) exits 1 naming the mesh, the estimate
# and the limit, before any output; --memory-limit off and a large enough limit let it run.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
expect_exit 0 "tiny mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.25 --algorithm delaunay -o ell.mesh
SIM=("$CF" simulate ell.mesh --steps 10 --snapshot-steps 5)

expect_exit 0 "run with the estimate logged" -- "${SIM[@]}" --out ok.h5
expect_out "simulate: estimated memory" "estimate logged"
expect_out "3 snapshots" "snapshot count in the estimate"
expect_out "; limit " "limit logged"
# The logged estimate is the one the refusal quotes.
est=$(grep -o 'estimated memory [0-9.]* [KMG]*i*B' <<<"$OUT" | head -1 | sed 's/estimated memory //')

expect_exit 1 "over CORTEXFOLD_MEMORY_LIMIT" -- env CORTEXFOLD_MEMORY_LIMIT=64K "${SIM[@]}" --out env.h5
expect_out "ell.mesh: the run needs about" "refusal names the mesh"
expect_out "CORTEXFOLD_MEMORY_LIMIT allows 64.0 KiB" "refusal names the limit and its source"
expect_out "--memory-limit SIZE|off" "refusal says how to override"
[ -n "$est" ] && expect_out "needs about $est" "refusal quotes the logged estimate"
expect_exit 1 "over --memory-limit" -- "${SIM[@]}" --out opt.h5 --memory-limit 100K
expect_out "--memory-limit allows 100.0 KiB" "option named as the source"
expect_exit 0 "--memory-limit off overrides the environment" -- env CORTEXFOLD_MEMORY_LIMIT=64K "${SIM[@]}" --out off.h5 --memory-limit off --quiet
expect_exit 0 "a large enough limit" -- "${SIM[@]}" --out big.h5 --memory-limit 2G --quiet
for f in env.h5 env.h5.ckpt.h5 opt.h5 opt.h5.ckpt.h5; do
  [ -e "$f" ] && { echo "FAIL: $f written by a refused run"; fail=1; }
done
[ -f off.h5 ] && [ -f big.h5 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: allowed runs wrote no result"; fail=1; }

printf '[mesh]\npath = "ell.mesh"\n[grid]\na_values = [1.0]\nb_values = [1.0]\n[snapshots]\nsteps = [10]\n[analysis]\ntextures = ["A1"]\nrender = false\n' > one.toml
expect_exit 1 "study over --memory-limit" -- "$CF" study one.toml --out st_refused --memory-limit 64K --no-figures
expect_out "ell.mesh: the run needs about" "study refusal names the reference mesh"
if ls st_refused/members/*.h5 >/dev/null 2>&1; then echo "FAIL: a member file was written by a refused study"; fail=1; fi
expect_exit 0 "study with the estimate logged" -- "$CF" study one.toml --out st --no-figures
expect_out "member 0 a1.0000_b1.0000: estimated memory" "study member logs its estimate"
finish
