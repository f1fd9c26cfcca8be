// SPDX-License-Identifier: MIT
// libFuzzer target for the scene and suite readers and the model builder:
//   tools/sanitize.sh builds it (clang, -fsanitize=fuzzer,address,undefined) and runs it for a
//   bounded time on the example scenes, the extremes and the suites as seeds. An input it finds
//   that crashes goes into tests/fuzz/crashes/, which fuzz_regression_test.cc replays.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  jb::fuzz::FuzzOneInput(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
