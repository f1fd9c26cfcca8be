// SPDX-License-Identifier: MIT
// Small results folders for the compare and merge tests: runs.csv written with ToCsvLine.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"

namespace jb::testing {

// A fresh, empty folder under the gtest temporary directory, named after the running test.
inline std::string FreshDir(const std::string& leaf) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "jb_harness" /
                                    (std::string(info->test_suite_name()) + "." + info->name()) /
                                    leaf;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline RunRow Row(const std::string& case_name, int elements, int index, double error,
                  const std::string& status = "converged", double wall_seconds = 1.0) {
  RunRow r;
  r.case_name = case_name;
  r.solver = "ceres-energy";
  r.elements = elements;
  r.tolerance = 1e-10;
  r.status = status;
  r.iterations = 7;
  r.wall_seconds = wall_seconds;
  r.error = error;
  r.residual = 1e-11;
  r.energy = -0.5;
  r.index = index;
  return r;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// DIR/runs.csv holding `rows`; returns DIR.
inline std::string WriteRuns(const std::string& dir, const std::vector<RunRow>& rows) {
  std::string text = RunCsvHeader() + "\n";
  for (const RunRow& r : rows) text += ToCsvLine(r) + "\n";
  WriteText(dir + "/runs.csv", text);
  return dir;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace jb::testing
