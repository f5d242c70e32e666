#!/usr/bin/env bash
# aarch64 stage: cross-builds the kernels and their tests (preset `aarch64`: Debian's
# g++-aarch64-linux-gnu, cmake/aarch64-linux-gnu.cmake) and runs them under user-mode emulation
# (qemu-aarch64-static -L /usr/aarch64-linux-gnu), including the cross-ISA bit fixtures
# (tests/kernels/test_isa_bits.cpp): their hashes are fixed constants produced by the x86-64
# baseline kernels, and the script also prints the aarch64 and the x86-64 hashes side by side
# when the x86-64 test binary is built (build/release). Emulated speed means nothing.
#   bash scripts/test-aarch64.sh            (needs: apt-get install g++-aarch64-linux-gnu qemu-user-static googletest)
set -euo pipefail
cd "$(dirname "$0")/.."
for tool in aarch64-linux-gnu-g++ aarch64-linux-gnu-objdump qemu-aarch64-static; do
  command -v "$tool" >/dev/null || { echo "test-aarch64: $tool not found (apt-get install -y g++-aarch64-linux-gnu qemu-user-static)" >&2; exit 2; }
done
[ -d /usr/src/googletest ] || { echo "test-aarch64: /usr/src/googletest not found (apt-get install -y googletest)" >&2; exit 2; }
t0=$(date +%s)
cmake --preset aarch64 >/dev/null
cmake --build --preset aarch64 -j2
# no fused multiply-add may be left in the kernels (-ffp-contract=off; Eigen's NEON pmadd
# unfused by -U__ARM_FEATURE_FMA, cmake/kernels_only.cmake): it would change the bits
fused=$(for o in build/aarch64/CMakeFiles/cortexfold_kernels.dir/kernels/*.o; do
  aarch64-linux-gnu-objdump -d "$o"; done | grep -cE '\s(fmla|fmls|fmadd|fmsub|fnmadd|fnmsub)\s' || true)
if [ "$fused" != 0 ]; then
  echo "test-aarch64: $fused fused multiply-add instructions in the kernel objects (they change the bits)" >&2
  exit 1
fi
export OMP_NUM_THREADS=2
ctest --preset aarch64
# the bits side by side: aarch64 (emulated) and, if built, x86-64
emu=(qemu-aarch64-static -L /usr/aarch64-linux-gnu)
"${emu[@]}" build/aarch64/test_kernels --gtest_filter='IsaBits.EveryKernelVariant*' | grep '^ISA_BITS' | sed 's/^ISA_BITS/aarch64/' > build/aarch64/isa_bits.txt
if [ -x build/release/tests/test_kernels ]; then
  build/release/tests/test_kernels --gtest_filter='IsaBits.EveryKernelVariant*' | grep '^ISA_BITS' | sed 's/^ISA_BITS/x86-64/' > build/aarch64/isa_bits_x86.txt
  # one (case, hash) pair per case on each side: the x86 test asserts that its ISAs agree
  if ! diff <(awk '{print $2, $4}' build/aarch64/isa_bits.txt | sort -u) \
            <(awk '{print $2, $4}' build/aarch64/isa_bits_x86.txt | sort -u); then
    paste build/aarch64/isa_bits.txt build/aarch64/isa_bits_x86.txt
    echo "test-aarch64: aarch64 bits differ from the x86-64 ones" >&2
    exit 1
  fi
  echo "test-aarch64: $(wc -l < build/aarch64/isa_bits.txt) aarch64 hashes equal the x86-64 ones (every ISA there)"
fi
echo "test-aarch64: done in $(( $(date +%s) - t0 )) s"
