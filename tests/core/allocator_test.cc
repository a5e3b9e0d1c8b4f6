#include "core/allocator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace dvr::core {
namespace {

#if defined(__GLIBC__)
// ctest runs every test in its own process, so the policy set here reaches no other test.
TEST(Allocator, FreedBlocksStayInTheHeapInsteadOfFreshPages) {
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") != nullptr || std::getenv("MALLOC_MMAP_THRESHOLD_") != nullptr) {
    GTEST_SKIP() << "glibc's allocator is configured by the environment";
  }
  const AllocatorPolicy p = keep_freed_memory();
  EXPECT_TRUE(p.applied());
  EXPECT_EQ(p.trim_threshold, std::size_t{256} << 20);
  EXPECT_EQ(p.mmap_threshold, std::size_t{32} << 20);

  // glibc's defaults serve an 8 MB block from its own mmap region and unmap it on free. With the
  // policy it comes from the heap (no mmapped bytes added) and the heap keeps it after free.
  constexpr std::size_t kBlock = std::size_t{8} << 20;
  const struct mallinfo2 before = mallinfo2();
  char* volatile block = static_cast<char*>(std::malloc(kBlock));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBlock);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_LT(during.hblkhd, before.hblkhd + kBlock) << "the block was mmapped";
  EXPECT_GE(during.arena, before.arena + kBlock) << "the heap did not grow by the block";
  std::free(block);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.arena, before.arena + kBlock) << "the freed block was returned to the kernel";
  EXPECT_GE(after.fordblks, kBlock) << "the freed block is not free heap memory";
}

TEST(Allocator, ParametersSetInTheEnvironmentAreLeftToIt) {
  // glibc reads MALLOC_*_ at its first allocation, long before this runs; what counts here is
  // that keep_freed_memory() does not override a parameter the user set.
  ASSERT_EQ(setenv("MALLOC_TRIM_THRESHOLD_", "1048576", 1), 0);
  const AllocatorPolicy p = keep_freed_memory();
  EXPECT_EQ(p.trim_threshold, 0u);
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr) {
    EXPECT_EQ(p.mmap_threshold, std::size_t{32} << 20);
    EXPECT_TRUE(p.applied());
  }
  unsetenv("MALLOC_TRIM_THRESHOLD_");
}
#endif

}  // namespace
}  // namespace dvr::core
