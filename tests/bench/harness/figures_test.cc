// SPDX-License-Identifier: MIT
// `jointbench figures DIR`: figures and tables from a runs.csv, whose observed order the table
// states (a midpoint-rule case at order 2 from a computed run).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/harness/runner.h"

namespace jb {
namespace {

TEST(Figures, WritesFiguresAndTheOrderTable) {
  Suite s;
  s.name = "fig";
  s.cases = {"pure-bending-quarter"};
  s.solvers = {SuiteSolver{"ceres-energy", "ceres-energy", {}, 1 << 30}};
  s.meshes = {8, 16, 32};
  s.tolerances = {1e-9};
  RunnerOptions o;
  o.out_dir = ::testing::TempDir() + "jb_figures";
  std::filesystem::remove_all(o.out_dir);
  RunSuite(s, o);
  const std::string cmd = std::string(JB_BINARY) + " figures " + o.out_dir + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/figures/convergence_pure-bending-quarter.pdf"));
  EXPECT_TRUE(
      std::filesystem::exists(o.out_dir + "/figures/work_precision_pure-bending-quarter.png"));
  std::ifstream in(o.out_dir + "/tables/orders.tex");
  const std::string tex((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(tex.find("pure-bending-quarter & 2.00"), std::string::npos) << tex;
}

}  // namespace
}  // namespace jb
