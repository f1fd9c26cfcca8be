// SPDX-License-Identifier: MIT
#include "bench/harness/allocator.h"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace jb {

bool KeepFreedMemory() {
#if defined(__GLIBC__)
  const char* env = std::getenv("JB_KEEP_FREED_MEMORY");
  if (env && std::strcmp(env, "0") == 0) return false;
  constexpr int kMB = 1 << 20;
  return mallopt(M_TRIM_THRESHOLD, 256 * kMB) == 1 && mallopt(M_MMAP_THRESHOLD, 32 * kMB) == 1;
#else
  return false;
#endif
}

}  // namespace jb
