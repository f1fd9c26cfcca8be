// SPDX-License-Identifier: MIT
#include "bench/cli/cli.h"
#include "bench/harness/allocator.h"

int main(int argc, char** argv) {
  jb::KeepFreedMemory();  // each solve's buffers reused by the next (bench/harness/allocator.h)
  return jb::RunCli(argc, argv);
}
