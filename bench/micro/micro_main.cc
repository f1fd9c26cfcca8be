// SPDX-License-Identifier: MIT
// Entry point of jointbench_micro; the benchmarks register themselves in the other files of
// bench/micro/ (see bench/micro/README.md for the command line).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
