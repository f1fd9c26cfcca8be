// SPDX-License-Identifier: MIT
// The allocator settings of jointbench's programs (the command line, the Python module, the
// micro benchmarks): memory freed at the end of a solve stays mapped for the next one.
//
// Why. A solve allocates its buffers (the tangent pattern and values, the band factor, scratch
// vectors) and frees them at its end. glibc's malloc hands the top of its heap back to the
// kernel once enough of it is free (M_TRIM_THRESHOLD) and serves large blocks with fresh
// mappings (M_MMAP_THRESHOLD), so the next solve touches its buffers for the first time again:
// one page fault per 4 KB page, which is expensive on virtual machines. On the 45-degree bend at
// N = 1024 that was half the time of a converged newton-rtr solve (docs/performance.md, "The
// allocator"; ./build/jointbench_micro --benchmark_filter=Solve/bend45/newton-rtr/1024, and
// the same with JB_KEEP_FREED_MEMORY=0).
//
// KeepFreedMemory sets M_TRIM_THRESHOLD to 256 MB and M_MMAP_THRESHOLD to 32 MB: up to 256 MB
// of free heap stays mapped, and blocks of 32 MB and more (the largest arrays of a solve of 1e5
// elements) are still mapped and unmapped on their own, so the heap never keeps those. The
// environment variable JB_KEEP_FREED_MEMORY=0 leaves glibc's defaults (for a comparison, or a
// process that must give memory back). A no-op without glibc.
#pragma once

namespace jb {

// True if the settings were applied.
bool KeepFreedMemory();

}  // namespace jb
