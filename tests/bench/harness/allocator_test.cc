// SPDX-License-Identifier: MIT
// KeepFreedMemory (bench/harness/allocator.h): after it, a block of 16 MB (below its mmap
// threshold of 32 MB, above glibc's default of 128 KB) comes from the heap and, freed, stays
// there as free heap (mallinfo2's fordblks), where glibc's defaults would have unmapped it; and
// JB_KEEP_FREED_MEMORY=0 leaves the defaults. Under AddressSanitizer (tools/sanitize.sh) the
// allocator is the sanitizer's, which ignores mallopt: KeepFreedMemory then says so (false).
#include "bench/harness/allocator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace jb {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define JB_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define JB_TEST_ASAN 1
#endif

#if defined(JB_TEST_ASAN)
TEST(KeepFreedMemory, SaysSoWhenTheAllocatorIsTheSanitizers) {
  ASSERT_EQ(unsetenv("JB_KEEP_FREED_MEMORY"), 0);
  EXPECT_FALSE(KeepFreedMemory());
}
#elif defined(__GLIBC__) && __GLIBC_PREREQ(2, 33)  // mallinfo2
TEST(KeepFreedMemory, AFreedBlockStaysInTheHeap) {
  ASSERT_EQ(unsetenv("JB_KEEP_FREED_MEMORY"), 0);
  ASSERT_TRUE(KeepFreedMemory());
  constexpr size_t kBytes = size_t(16) << 20;
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);               // touched: its pages are resident
  asm volatile("" : : "g"(block) : "memory");  // the block escapes: not optimised away
  const size_t free_before = mallinfo2().fordblks;
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, free_before + kBytes) << "the freed block left the heap";
}

TEST(KeepFreedMemory, TheEnvironmentVariableLeavesTheDefaults) {
  ASSERT_EQ(setenv("JB_KEEP_FREED_MEMORY", "0", 1), 0);
  EXPECT_FALSE(KeepFreedMemory());
  ASSERT_EQ(unsetenv("JB_KEEP_FREED_MEMORY"), 0);
}
#endif

}  // namespace
}  // namespace jb
