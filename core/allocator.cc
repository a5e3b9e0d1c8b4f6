#include "core/allocator.h"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace dvr::core {

AllocatorPolicy keep_freed_memory() {
  AllocatorPolicy p;
#if defined(__GLIBC__)
  constexpr std::size_t kTrim = std::size_t{256} << 20;
  constexpr std::size_t kMmap = std::size_t{32} << 20;  // glibc's maximum on 64-bit systems
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr && mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrim)) == 1) {
    p.trim_threshold = kTrim;
  }
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr && mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmap)) == 1) {
    p.mmap_threshold = kMmap;
  }
#endif
  return p;
}

}  // namespace dvr::core
