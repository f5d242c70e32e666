// Process-wide tuning of glibc's allocator for cortexfold's workload (large numeric arrays that
// are allocated and freed many times: sparse-matrix assembly, Cholesky factors, ARPACK bases).
#pragma once

namespace cf {

/// Keeps freed memory of up to 32 MB per block inside the process instead of returning it to
/// the kernel, so repeated large allocations reuse pages that are already mapped.
///
/// Why: glibc serves blocks above a (dynamic) threshold with mmap and unmaps them on free, so
/// each new array page-faults its memory in again - measured: page faults were 19 % of the
/// surface-analysis time on a 163k-vertex surface on this VM, and this call cut the whole
/// analysis from 5.1-5.7 s to 4.3-4.8 s (bench/bench_analysis --levels 7). Peak RSS grows by
/// ~3 %. Blocks above 32 MB (glibc's largest mmap threshold) are still mapped and unmapped.
/// Call once, first thing in main(); idempotent; a no-op on other C libraries.
void tune_allocator_for_large_arrays();

}  // namespace cf
