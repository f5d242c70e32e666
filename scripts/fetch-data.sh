#!/usr/bin/env bash
# Fetches the public real-brain files that the docs, studies/*.toml and the tests use, from
# the public repositories they were published in, and checks each against its SHA-256 below.
#
#   bash scripts/fetch-data.sh [--offline] [--dest DIR]
#
# Destination: --dest, else $CORTEXFOLD_DATA, else data/ in the repository (gitignored;
# studies/*.toml point at ../data/). A file already there with the right hash is kept. A file
# whose download fails (no network) is copied from a local copy of the shared data folder,
# $CORTEXFOLD_SHARED_DIR/data when that is set, else ../shared/data next to the repository, if
# one is there with the right hash; else the script says what to download by hand. --offline skips the downloads.
# A file with another hash is never installed. Exit 0 when every file is in place, 1 when one
# is missing or has the wrong hash, 2 for a bad command line.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="${CORTEXFOLD_DATA:-$root/data}"
offline=0
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --offline) offline=1 ;;
    --dest)
      [ $# -ge 2 ] || { echo "fetch-data: --dest needs a folder" >&2; exit 2; }
      dest="$2"; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "fetch-data: unknown argument '$1' (use --offline, --dest DIR)" >&2; usage >&2; exit 2 ;;
  esac
  shift
done

# name | SHA-256 | bytes | URL (pinned to a commit) | where it comes from | licence
# rousseau/BrainGrowth states no licence; the dHCP data it derives from are released by the
# developing Human Connectome Project under its own terms (https://www.developingconnectome.org).
BG="https://raw.githubusercontent.com/rousseau/BrainGrowth/41c6dece8457a81c91d260f18f92d35c4de3b4e4"
FB="https://raw.githubusercontent.com/garyptchoi/ferret-brain-morphogenesis/7e7564e7ec4019806bf94238d43ab305cb4ba689"
FILES=(
  "dhcp_fetal_brain.mesh|9034dba68cb22e506307d49dd7233c968257479aa2a213cf81ca87b439e75291|1103020|$BG/data/dhcpbrain_ras_iso_fine.mesh|github.com/rousseau/BrainGrowth data/dhcpbrain_ras_iso_fine.mesh (dHCP fetal brain, tetrahedral mesh)|not stated"
  "sphere5.mesh|dbf8c27c10fab2bdcfa30d8dd70b9b5b1f72f245c313c8b4559b5683a6d6de3a|1932307|$BG/data/sphere5.mesh|github.com/rousseau/BrainGrowth data/sphere5.mesh (sphere-like tetrahedral mesh)|not stated"
  "rh.gii|e15a5603d0935d14e5485d5af86e2dbc92b4a7f305df0a2ec94e5d83e8164d12|1967616|$BG/data/rh.gii|github.com/rousseau/BrainGrowth data/rh.gii (folded cortical surface, GIFTI)|not stated"
  "ferret_P0_smooth.off|8d2b3af909c855f79337af9bc7be545a5f43dd121c80c6a94f3a53337f9c8921|1811034|$FB/data/continuous/P0_continuous1.off|github.com/garyptchoi/ferret-brain-morphogenesis data/continuous/P0_continuous1.off (simulated ferret brain at P0, OFF)|Apache-2.0"
)

sha() { sha256sum "$1" 2>/dev/null | cut -d' ' -f1; }
if [ -n "${CORTEXFOLD_SHARED_DIR:-}" ]; then
  shared_dirs=("$CORTEXFOLD_SHARED_DIR/data")
else
  shared_dirs=("$root/../shared/data")
fi

download() {  # url out -> 0 when a file was downloaded
  if command -v curl >/dev/null 2>&1; then
    curl --fail --silent --show-error --location --connect-timeout 15 --max-time 600 -o "$2" "$1"
  elif command -v wget >/dev/null 2>&1; then
    wget --quiet --timeout=15 -O "$2" "$1"
  else
    echo "  neither curl nor wget is installed" >&2
    return 1
  fi
}

mkdir -p "$dest" || { echo "fetch-data: cannot create $dest" >&2; exit 1; }
missing=0
for entry in "${FILES[@]}"; do
  IFS='|' read -r name hash bytes url origin licence <<<"$entry"
  out="$dest/$name"
  echo "$name: from $origin"
  echo "  url: $url"
  echo "  licence: $licence; SHA-256 $hash ($bytes bytes)"
  if [ -f "$out" ]; then
    if [ "$(sha "$out")" = "$hash" ]; then
      echo "  present in $dest, SHA-256 ok"
      continue
    fi
    echo "  $out has another SHA-256 ($(sha "$out")): replacing it"
    rm -f "$out"
  fi
  tmp="$out.part-$$"
  if [ "$offline" = 0 ]; then
    if download "$url" "$tmp"; then
      got="$(sha "$tmp")"
      if [ "$got" = "$hash" ]; then
        mv "$tmp" "$out" && echo "  downloaded to $out, SHA-256 ok" && continue
      fi
      echo "  REFUSED the download: SHA-256 $got, expected $hash (the upstream file changed or the download is corrupt)"
    else
      echo "  download failed (offline?)"
    fi
    rm -f "$tmp"
  fi
  copied=0
  for d in "${shared_dirs[@]}"; do
    [ -f "$d/$name" ] || continue
    got="$(sha "$d/$name")"
    if [ "$got" != "$hash" ]; then
      echo "  REFUSED $d/$name: SHA-256 $got, expected $hash (a modified or corrupt copy)"
      continue
    fi
    if cp "$d/$name" "$tmp" && [ "$(sha "$tmp")" = "$hash" ] && mv "$tmp" "$out"; then
      echo "  copied from $d/$name, SHA-256 ok"
      copied=1
      break
    fi
    rm -f "$tmp"
  done
  if [ "$copied" = 0 ]; then
    echo "  MISSING: download $url by hand and save it as $out (SHA-256 must be $hash)"
    missing=$((missing + 1))
  fi
done
if [ "$missing" -gt 0 ]; then
  echo "fetch-data: $missing of ${#FILES[@]} files are missing in $dest (see above)" >&2
  exit 1
fi
echo "fetch-data: all ${#FILES[@]} files are in $dest"
