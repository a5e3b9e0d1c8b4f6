// Process-wide allocator policy for NLP-heavy programs (dvr, the benchmarks).
//
// A path NLP allocates and frees the same large blocks in every Ipopt iteration (MUMPS's
// factorization workspace, Ipopt's vectors). glibc returns freed memory at the top of the heap to
// the kernel once it exceeds M_TRIM_THRESHOLD (128 KB by default) and serves blocks from 128 KB
// up with fresh mmap pages, so the next iteration page-faults the same memory in again: 13 % of
// a pushing path's time was in the kernel and 9 % in memset (docs/benchmarks.md, "Keeping freed
// memory"). keep_freed_memory() keeps up to 256 MB of freed memory in the heap and serves blocks
// below 32 MB (glibc's largest mmap threshold) from it. The numbers do not change, only where the
// memory comes from; peak resident memory stays within a few percent. It saves kernel time: 12-19 %
// of the CPU when the cores are oversubscribed, nothing measurable on a 2-worker evaluation.
//
// A parameter whose glibc environment variable (MALLOC_TRIM_THRESHOLD_, MALLOC_MMAP_THRESHOLD_)
// is set is left to it. Without glibc the call does nothing.
#pragma once

#include <cstddef>

namespace dvr::core {

struct AllocatorPolicy {
  std::size_t trim_threshold = 0;  // bytes set as M_TRIM_THRESHOLD (0: left as it was)
  std::size_t mmap_threshold = 0;  // bytes set as M_MMAP_THRESHOLD (0: left as it was)
  // False: not glibc, or both parameters left to the environment.
  bool applied() const { return trim_threshold != 0 || mmap_threshold != 0; }
};

// Call once at program start, before the first solve. Returns what it set.
AllocatorPolicy keep_freed_memory();

}  // namespace dvr::core
