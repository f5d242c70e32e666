#!/usr/bin/env bash
# scripts/fetch-data.sh without network (--offline): the files come from a local copy of the
# shared data folder with their SHA-256 checked; a corrupted copy is refused and not
# installed; with no copy the script names the URL to download by hand and exits 1; a file
# already in place is kept. Skips (77) when the shared data folder is absent.
source "$(dirname "$0")/common.sh"
cd "$SCRATCH"
FETCH="${CORTEXFOLD_SOURCE_DIR}/scripts/fetch-data.sh"
NAMES="dhcp_fetal_brain.mesh sphere5.mesh rh.gii ferret_P0_smooth.off"
for n in $NAMES; do
  if [ ! -f "$SHARED_DATA/$n" ]; then
    echo "SKIP: $SHARED_DATA/$n absent (set CORTEXFOLD_SHARED_DIR to the shared folder)"
    exit 77
  fi
done
mkdir -p good/data bad/data
for n in $NAMES; do cp "$SHARED_DATA/$n" good/data/ && cp "$SHARED_DATA/$n" bad/data/; done
# One flipped byte in the middle of the dHCP mesh.
/usr/bin/python3 -c "
p='bad/data/dhcp_fetal_brain.mesh'; b=bytearray(open(p,'rb').read()); b[len(b)//2]^=1; open(p,'wb').write(bytes(b))"

expect_exit 0 "fetch from a good copy" -- env CORTEXFOLD_SHARED_DIR="$PWD/good" CORTEXFOLD_DATA="$PWD/d1" bash "$FETCH" --offline
expect_out "copied from $PWD/good/data/dhcp_fetal_brain.mesh, SHA-256 ok" "dhcp copied"
expect_out "licence: Apache-2.0" "licence stated"
expect_out "url: https://raw.githubusercontent.com/rousseau/BrainGrowth/" "source URL printed"
expect_out "fetch-data: all 4 files are in $PWD/d1" "summary"
for n in $NAMES; do
  if cmp -s "$SHARED_DATA/$n" "d1/$n"; then pass_count=$((pass_count + 1)); else echo "FAIL: d1/$n differs"; fail=1; fi
done

expect_exit 0 "second run keeps the files" -- env CORTEXFOLD_SHARED_DIR=/nonexistent CORTEXFOLD_DATA="$PWD/d1" bash "$FETCH" --offline
expect_out "present in $PWD/d1, SHA-256 ok" "present files kept"

expect_exit 1 "corrupted copy is refused" -- env CORTEXFOLD_SHARED_DIR="$PWD/bad" bash "$FETCH" --offline --dest "$PWD/d2"
expect_out "REFUSED $PWD/bad/data/dhcp_fetal_brain.mesh: SHA-256" "corruption named"
expect_out "MISSING: download https://raw.githubusercontent.com/rousseau/BrainGrowth/41c6dece8457a81c91d260f18f92d35c4de3b4e4/data/dhcpbrain_ras_iso_fine.mesh by hand" "hand download explained"
expect_out "fetch-data: 1 of 4 files are missing" "one missing"
if [ -e d2/dhcp_fetal_brain.mesh ]; then echo "FAIL: the corrupted file was installed"; fail=1; else pass_count=$((pass_count + 1)); fi
if [ -f d2/rh.gii ]; then pass_count=$((pass_count + 1)); else echo "FAIL: the good files were not installed"; fail=1; fi

# A corrupted file already in the destination is replaced by the good copy.
cp bad/data/dhcp_fetal_brain.mesh d1/
expect_exit 0 "corrupted destination file replaced" -- env CORTEXFOLD_SHARED_DIR="$PWD/good" CORTEXFOLD_DATA="$PWD/d1" bash "$FETCH" --offline
expect_out "has another SHA-256" "corrupted destination named"
if cmp -s "$SHARED_DATA/dhcp_fetal_brain.mesh" d1/dhcp_fetal_brain.mesh; then pass_count=$((pass_count + 1)); else echo "FAIL: not replaced"; fail=1; fi

expect_exit 2 "bad option" -- bash "$FETCH" --bogus
expect_out "unknown argument '--bogus'" "bad option named"
finish
