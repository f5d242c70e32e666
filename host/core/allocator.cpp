#include "host/core/allocator.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cf {

void tune_allocator_for_large_arrays() {
#if defined(__GLIBC__)
  // 32 MB: glibc's DEFAULT_MMAP_THRESHOLD_MAX on 64-bit; setting it also fixes the threshold
  // (no dynamic adjustment), so behaviour does not depend on the allocation history.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  // Keep up to 512 MB of free memory at the top of the heap instead of trimming it back.
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TOP_PAD, 64 * 1024 * 1024);
#endif
}

}  // namespace cf
