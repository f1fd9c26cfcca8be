// SPDX-License-Identifier: MIT
// Entry point of jointbench_micro; the benchmarks register themselves in the other files of
// bench/micro/ (see bench/micro/README.md for the command line). The allocator is set as in the
// command line (bench/harness/allocator.h), so that solves are timed as a user runs them;
// JB_KEEP_FREED_MEMORY=0 times them with glibc's defaults.
#include <benchmark/benchmark.h>

#include "bench/harness/allocator.h"

int main(int argc, char** argv) {
  jb::KeepFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
