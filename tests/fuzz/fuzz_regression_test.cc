// SPDX-License-Identifier: MIT
// Replays every input of tests/fuzz/crashes/ (inputs the fuzzer found to crash, kept once
// fixed) and of the fuzzer's seeds through the fuzzer's own function (tests/fuzz/fuzz_input.h):
// each must be accepted or rejected with an InputError, never crash or escape otherwise.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/fuzz/fuzz_input.h"

namespace jb {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(FuzzRegression, EveryFoundInputIsAcceptedOrRejectedCleanly) {
  int n = 0;
  for (const char* dir : {"/tests/fuzz/crashes", "/data/scenes", "/data/extremes", "/data/suites"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(JB_SOURCE_DIR) + dir)) {
      if (!e.is_regular_file()) continue;
      EXPECT_NO_THROW(fuzz::FuzzOneInput(Read(e.path()))) << e.path();
      ++n;
    }
  EXPECT_GT(n, 30);
}

// The seeds are valid scenes: the fuzzer's function accepts them (a scene that reads assembles
// and has a finite energy), so a rejection here would be a reader regression, not fuzz noise.
TEST(FuzzRegression, TheExampleScenesRead) {
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(JB_SOURCE_DIR) + "/data/scenes"))
    EXPECT_NO_THROW(ReadSceneString(Read(e.path()), e.path().string())) << e.path();
}

}  // namespace
}  // namespace jb
