#!/usr/bin/env bash
# The bad-config corpus (tests/data/bad/config/MANIFEST.tsv): every run config given to
# `cortexfold simulate --config` and every study config given to `cortexfold study` exits with
# the manifest's code (2 for every config error; never 3 = internal error, never a signal),
# prints "cortexfold: error:", names the file (and the line, where the manifest gives one) and
# contains the expected fragment (the dotted key, or the parser's description), and leaves no
# output behind (no --out file, no checkpoint, no study folder). Then the bad command lines
# around configs: missing or folder config paths, bad --set assignments, bad --memory-limit.
# A valid config with the same harness succeeds (the checks can fail).
source "$(dirname "$0")/common.sh"
BAD="${CORTEXFOLD_SOURCE_DIR}/tests/data/bad/config"
[ -f "$BAD/MANIFEST.tsv" ] || { echo "FAIL: $BAD/MANIFEST.tsv missing"; exit 1; }
cd "$SCRATCH"
expect_exit 0 "tiny mesh" -- "$CF" mesh ellipsoid --axes 1,0.8,0.65 --size 0.3 --algorithm delaunay -o ell.mesh
[ -f ell.mesh ] || { echo "FAIL: no mesh to run on"; finish; }

# Control: a valid run config through the same command succeeds and writes its result.
printf '[growth]\nalpha1 = 1.85\nmode = "isotropic"\n[solver]\nscatter = "element"\n' > good.toml
expect_exit 0 "valid run config" -- "$CF" simulate ell.mesh --out good.h5 --steps 10 --config good.toml --quiet
[ -f good.h5 ] && pass_count=$((pass_count + 1)) || { echo "FAIL: the valid config wrote no result"; fail=1; }

n=0; nsim=0; nstudy=0
declare -A listed=()
# Tabs become \x1f first: bash's read merges consecutive tabs (whitespace IFS).
while IFS=$'\x1f' read -r file cmd want kind fragment line; do
  case "$file" in ''|'#'*) continue ;; esac
  n=$((n + 1)); listed[$file]=1
  [ -f "$BAD/$file" ] || { echo "FAIL: $file listed but absent"; fail=1; continue; }
  out="$SCRATCH/out_$n"
  case "$cmd" in
    simulate) nsim=$((nsim + 1))
      OUT=$("$CF" simulate ell.mesh --out "$out.h5" --steps 10 --config "$BAD/$file" 2>&1); code=$? ;;
    study) nstudy=$((nstudy + 1))
      OUT=$("$CF" study "$BAD/$file" --out "$out" --quiet --no-figures 2>&1); code=$? ;;
    *) echo "FAIL: $file: unknown command '$cmd' in the manifest"; fail=1; continue ;;
  esac
  bad=""
  [ "$code" -eq "$want" ] || bad="exit $code, expected $want"
  [ -z "$bad" ] && ! grep -qF "cortexfold: error:" <<<"$OUT" && bad="no 'cortexfold: error:' line"
  [ -z "$bad" ] && ! grep -qF -- "$file" <<<"$OUT" && bad="message does not name the file"
  [ -z "$bad" ] && [ -n "$fragment" ] && ! grep -qF -- "$fragment" <<<"$OUT" && bad="message lacks '$fragment'"
  if [ -z "$bad" ] && [ -n "${line:-}" ] && [ "$line" != "-" ] && ! grep -qF -- "$file:$line:" <<<"$OUT"; then
    bad="message does not name line $line"
  fi
  if [ -z "$bad" ] && { [ -e "$out.h5" ] || [ -e "$out.h5.ckpt.h5" ] || [ -e "$out" ]; }; then
    bad="output left behind: $(ls -d "$out"* 2>/dev/null | tr '\n' ' ')"
  fi
  if [ -n "$bad" ]; then
    echo "FAIL: $file ($kind, $cmd): $bad"; echo "$OUT" | head -5; fail=1
  else
    pass_count=$((pass_count + 1))
  fi
done < <(tr '\t' '\037' < "$BAD/MANIFEST.tsv")
echo "$n config cases ($nsim run configs, $nstudy study configs)"
[ "$nsim" -ge 15 ] && [ "$nstudy" -ge 15 ] || { echo "FAIL: corpus too small ($nsim run, $nstudy study configs)"; fail=1; }
for f in "$BAD"/*.toml; do
  b=$(basename "$f")
  [ -n "${listed[$b]:-}" ] || { echo "FAIL: $b is in the corpus folder but not in MANIFEST.tsv"; fail=1; }
done

# Bad command lines around configs.
SIM=("$CF" simulate ell.mesh --out cl.h5 --steps 10)
expect_exit 1 "missing --config file" -- "${SIM[@]}" --config no_such.toml
expect_out "cannot read config file no_such.toml" "missing config named"
expect_exit 1 "--config is a folder" -- "${SIM[@]}" --config "$BAD"
expect_out "is a folder" "folder config refused"
expect_exit 1 "missing study config" -- "$CF" study no_such_study.toml --out st
expect_out "no_such_study.toml: cannot read the study configuration" "missing study config named"
expect_exit 1 "study config is a folder" -- "$CF" study "$BAD" --out st
expect_out "is a folder" "folder study config refused"
expect_exit 2 "--set without =" -- "${SIM[@]}" --set mechanics.rho
expect_out "expected section.key=value" "--set syntax explained"
expect_exit 2 "--set non-number" -- "${SIM[@]}" --set mechanics.rho=abc
expect_out "mechanics.rho must be a number" "--set type named"
expect_exit 2 "--set nan" -- "${SIM[@]}" --set mechanics.K=nan
expect_out "mechanics.K must be a finite number" "--set nan refused"
expect_exit 2 "--set out of range" -- "${SIM[@]}" --set mechanics.eps=2
expect_out "mechanics.eps must be in (0, 1)" "--set range named"
expect_exit 2 "--set bad enum" -- "${SIM[@]}" --set solver.scatter=fast
expect_out "solver.scatter must be one of block, element" "--set values listed"
expect_exit 2 "--set unknown key" -- "${SIM[@]}" --set mechanics.mu_grey=1
expect_out "unknown key 'mechanics.mu_grey'" "--set key named"
expect_exit 2 "--set after a valid --config" -- "${SIM[@]}" --config good.toml --set growth.H0=-1
expect_out "growth.H0 must be > 0" "--set validated after the config"
expect_exit 2 "bad --memory-limit" -- "${SIM[@]}" --memory-limit lots
expect_out "--memory-limit 'lots'" "bad memory limit named"
expect_exit 2 "bad study --memory-limit" -- "$CF" study "$CORTEXFOLD_SOURCE_DIR/tests/data/studies/tiny.toml" --out st --memory-limit 12Q
expect_out "--memory-limit '12Q'" "bad study memory limit named"
for f in cl.h5 cl.h5.ckpt.h5 st; do
  [ -e "$f" ] && { echo "FAIL: $f left by a refused command line"; fail=1; }
done
finish
