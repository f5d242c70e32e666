#!/usr/bin/env bash
# Install cortexfold's dependencies on Debian 12 (bookworm), in two tiers:
#   --tier main   what `cortexfold` itself needs: the build tools, the libraries it links and
#                 python3-h5py/matplotlib for the study's figures (scripts/demo.sh, README command 1);
#   --tier test   main plus everything the test suite and CI stages use: GoogleTest/Benchmark,
#                 sanitizers and fuzzing (clang), format/tidy, MPI, Slurm, the test tools
#                 (scripts/test.sh, README command 2). The default, so older callers get all.
# Idempotent: apt-get skips what is already installed. Run as root (or with sudo).
# CORTEXFOLD_SKIP_APT=1: do nothing. --list: print the tier's packages and exit.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
tier=test
list_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --tier) tier="${2:-}"; shift 2 ;;
    --tier=*) tier="${1#--tier=}"; shift ;;
    --list) list_only=1; shift ;;
    *) echo "install-deps: unknown argument '$1' (use --tier main|test, --list)" >&2; exit 2 ;;
  esac
done
case "$tier" in main|test) ;; *) echo "install-deps: --tier '$tier': use main or test" >&2; exit 2 ;; esac
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

# ---- MAIN tier: build `cortexfold` and run a study with its figures.
MAIN_PKGS=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsuitesparse-dev libopenblas-dev libarpack2-dev
  libhdf5-dev libgmsh-dev
  libnanoflann-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  libqhull-dev
  python3-numpy python3-h5py python3-matplotlib
)

# ---- TEST tier: add new test-only packages here, one group per line with a comment.
TEST_PKGS=(
  # GoogleTest and Google Benchmark (tests/, bench/)
  libgtest-dev libgmock-dev libbenchmark-dev
  # test tools: h5dump/h5ls, the gmsh binary, nibabel for the GIFTI checks, Spectra (reference eigensolver)
  hdf5-tools gmsh python3-nibabel libspectra-dev
  # a real client for the export/XDMF tests (tests/cli/export_paraview.sh: pvpython under xvfb-run)
  paraview python3-paraview xvfb
  # Connectome Workbench (wb_command -file-information checks the GIFTI files;
  # GiftiMeta.WorkbenchRecognisesTheStructureAndNothingIsInvalid skips without it)
  connectome-workbench
  # sanitizer and fuzz stages of scripts/test.sh: clang with its sanitizer/libFuzzer runtimes,
  # and LLVM's OpenMP runtime with the Archer tool (libarcher.so) for ThreadSanitizer
  clang libclang-rt-14-dev libomp-14-dev
  # format and tidy stages (scripts/check-format.sh, scripts/check-tidy.sh)
  clang-format clang-tidy
  # aarch64 stage (scripts/test-aarch64.sh): cross compiler, user-mode emulator, GoogleTest sources
  g++-aarch64-linux-gnu qemu-user-static googletest
  # the MPI study driver and its test
  openmpi-bin libopenmpi-dev
  # the one-machine Slurm cluster of tests/slurm
  slurm-wlm munge
)

PKGS=("${MAIN_PKGS[@]}")
if [ "$tier" = test ]; then PKGS+=("${TEST_PKGS[@]}"); fi
if [ "$list_only" = 1 ]; then printf '%s\n' "${PKGS[@]}"; exit 0; fi
if [ -n "${CORTEXFOLD_SKIP_APT:-}" ]; then exit 0; fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages of the $tier tier present"
  exit 0
fi
echo "install-deps ($tier tier): installing ${missing[*]}"
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
