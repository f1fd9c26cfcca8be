// SPDX-License-Identifier: MIT
// The command-line contract: exit status 0 (converged), 1 (not converged), 2 (bad input), the
// JSON keys, and no output file on bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/shell.h"

namespace {

struct CliRun {
  int status;
  std::string err;
};

CliRun Jointbench(const std::string& args) {
  // One file per test process: ctest runs the tests of this file in parallel.
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string err_file = ::testing::TempDir() + "jb_cli_err_" + (t ? t->name() : "x") + "_" +
                               std::to_string(::getpid()) + ".txt";
  const std::string cmd = std::string(JB_BINARY) + " " + args + " 2>" + err_file + " >/dev/null";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err_file);
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(err_file.c_str());
  return {WEXITSTATUS(rc), err};
}

bool Exists(const std::string& p) { return std::ifstream(p).good(); }

TEST(Cli, SolveWritesTheContractJson) {
  const std::string out = ::testing::TempDir() + "jb_cli_out.json";
  std::remove(out.c_str());
  const CliRun r = Jointbench("solve " JB_SOURCE_DIR
                              "/data/scenes/two_link_pivot.yaml --elements 8 --tolerance 1e-9 "
                              "--json " +
                              out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"scene", "solver", "energy", "residual", "beams", "joints"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"name", "status", "iterations", "wall_seconds"})
    EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_EQ(j["solver"]["status"], "converged");
  ASSERT_EQ(j["beams"].size(), 2u);
  EXPECT_EQ(j["beams"][1]["id"], "b2");
  EXPECT_EQ(j["beams"][1]["nodes"].size(), 9u);
  EXPECT_EQ(j["beams"][1]["tip"]["directors"].size(), 3u);
  EXPECT_EQ(j["joints"][0]["type"], "pivot");
  EXPECT_LT(j["joints"][0]["angle"].get<double>(), 0.0);  // the load turns it clockwise
  EXPECT_FALSE(j["joints"][0]["at_bound"].get<bool>());
  EXPECT_LE(j["residual"].get<double>(), 1e-9);
}

// A scene without a `solver:` block solved without --solver uses newton-rtr (kDefaultSolver),
// which converges with its default options on the slenderest extreme scene at N = 1024
// (ceres-energy needed 1800 iterations and a minute there).
TEST(Cli, SceneWithoutSolverBlockUsesNewtonRtr) {
  const std::string out =
      ::testing::TempDir() + "jb_cli_default_" + std::to_string(::getpid()) + ".json";
  const CliRun r = Jointbench(
      "solve " JB_SOURCE_DIR "/data/extremes/slender-1e10.yaml --elements 1024 --json " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["solver"]["name"], "newton-rtr");
  EXPECT_EQ(j["solver"]["status"], "converged");
  EXPECT_LE(j["solver"]["iterations"].get<int>(), 12);
  std::remove(out.c_str());
}

TEST(Cli, NotConvergedExitsOneAndStillWritesJson) {
  const std::string out = ::testing::TempDir() + "jb_cli_nc.json";
  std::remove(out.c_str());
  const CliRun r = Jointbench(
      "solve " JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --max-iterations 1 --json " + out);
  EXPECT_EQ(r.status, 1);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NE(j["solver"]["status"], "converged");
}

TEST(Cli, BadInputExitsTwoWithFileLineKeyAndNoOutput) {
  const std::string scene = ::testing::TempDir() + "jb_bad.yaml";
  std::ofstream(scene) << "name: bad\nbeams:\n  - id: b1\n    length: -1.0\n    elements: 4\n"
                          "    section: {EA: 1, GA: 1, EI: 1, GJ: 1}\n";
  const std::string out = ::testing::TempDir() + "jb_bad_out.json";
  std::remove(out.c_str());
  const CliRun r = Jointbench("solve " + scene + " --json " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(scene + ":4: key 'beams[0].length'"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(out));
}

TEST(Cli, UnknownSolverIsBadInput) {
  const CliRun r =
      Jointbench("solve " JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --solver nope");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown solver 'nope'"), std::string::npos) << r.err;
}

TEST(Cli, FlowOptionsAreValidatedAndTheStiffnessMetricIsH1s) {
  const std::string scene = JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --elements 4 ";
  EXPECT_EQ(Jointbench("solve " + scene + "--solver gradient-flow-h1 --metric stiffness").status,
            0);
  // The explicit l2 flow is accepted and runs to an iteration cap: exit 1, status
  // max_iterations after exactly 50 steps. (Run to convergence it would race its 8 s time cap on
  // a loaded machine; its convergence is tested in tests/solvers/gradient_flow_test.cc without
  // a time cap.)
  const std::string json =
      ::testing::TempDir() + "jb_cli_explicit_" + std::to_string(::getpid()) + ".json";
  EXPECT_EQ(Jointbench("solve " JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --elements 1 "
                       "--solver gradient-flow-l2 --integrator explicit --max-iterations 50 "
                       "--json " +
                       json)
                .status,
            1);
  {
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["solver"]["status"], "max_iterations");
    EXPECT_EQ(j["solver"]["iterations"], 50);
  }
  std::remove(json.c_str());
  const CliRun l2 = Jointbench("solve " + scene + "--solver gradient-flow-l2 --metric stiffness");
  EXPECT_EQ(l2.status, 2);
  EXPECT_NE(l2.err.find("option of gradient-flow-h1"), std::string::npos) << l2.err;
  const CliRun bad = Jointbench("solve " + scene + "--solver gradient-flow-h1 --integrator rk4");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("integrator must be implicit or explicit, not 'rk4'"), std::string::npos)
      << bad.err;
}

TEST(Cli, MissingFileIsBadInput) {
  EXPECT_EQ(Jointbench("solve /nonexistent/scene.yaml").status, 2);
}

}  // namespace

namespace jb {
namespace {

using jb::testing::Shell;

// Python starts from an argument vector (bench/harness/python_process.h): a results folder whose
// path holds a space and a quote works (a shell string would have split or cut it), --reference
// reaches figures.py, and JB_PYTHON chooses the interpreter (one that does not exist: exit 2 and
// the reason).
TEST(Cli, FiguresRunPythonFromAnArgumentVector) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "jb fig's " + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::copy(JB_SOURCE_DIR "/tests/fixtures/results-small", dir);
  const std::string quoted = "\"" + dir + "\"";
  const auto [out, status] = Shell(std::string(JB_BINARY) + " figures " + quoted +
                                   " --reference " JB_SOURCE_DIR "/data/reference/beamdyn.json");
  EXPECT_EQ(status, 0) << out;
  EXPECT_TRUE(fs::exists(dir + "/figures/convergence_bending.pdf")) << out;
  const auto [err, bad] =
      Shell("JB_PYTHON=/nonexistent/python3 " + std::string(JB_BINARY) + " figures " + quoted);
  EXPECT_EQ(bad, 2);
  EXPECT_NE(err.find("cannot start /nonexistent/python3 (JB_PYTHON)"), std::string::npos) << err;
  fs::remove_all(dir);
}

// Every command's --help states the exit codes.
TEST(Cli, EveryHelpStatesTheExitCodes) {
  for (const char* command : {"", "solve", "solvers", "joints", "cases", "critical", "path", "run",
                              "compare", "merge", "summary", "figures", "race", "verify"}) {
    const auto [out, status] = Shell(std::string(JB_BINARY) + " " + command + " --help");
    EXPECT_EQ(status, 0) << command;
    EXPECT_NE(out.find("Exit status: 0 success; 1 no convergence"), std::string::npos)
        << command << ":\n"
        << out;
  }
}

}  // namespace
}  // namespace jb
