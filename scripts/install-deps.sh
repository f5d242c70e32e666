#!/usr/bin/env bash
# Install cortexfold's build and test dependencies on Debian 12 (bookworm).
# Idempotent: apt-get skips what is already installed. Run as root (or with sudo).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PKGS=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsuitesparse-dev libopenblas-dev libspectra-dev libarpack2-dev
  libhdf5-dev hdf5-tools libgmsh-dev gmsh
  libnanoflann-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  libqhull-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-h5py python3-matplotlib python3-nibabel
  # a real client for the export/XDMF tests (tests/cli/export_paraview.sh: pvpython under xvfb-run)
  paraview python3-paraview xvfb
  # test tier: Connectome Workbench (wb_command -file-information checks the GIFTI files;
  # GiftiMeta.WorkbenchRecognisesTheStructureAndNothingIsInvalid skips without it)
  connectome-workbench
  # sanitizer and fuzz stages of scripts/test.sh: clang with its sanitizer/libFuzzer runtimes,
  # and LLVM's OpenMP runtime with the Archer tool (libarcher.so) for ThreadSanitizer
  clang libclang-rt-14-dev libomp-14-dev
  # format and tidy stages (scripts/check-format.sh, scripts/check-tidy.sh)
  clang-format clang-tidy
  # aarch64 stage (scripts/test-aarch64.sh): cross compiler, user-mode emulator, GoogleTest sources
  g++-aarch64-linux-gnu qemu-user-static googletest
  openmpi-bin libopenmpi-dev
  slurm-wlm munge
)
if [ -n "${CORTEXFOLD_SKIP_APT:-}" ]; then exit 0; fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
