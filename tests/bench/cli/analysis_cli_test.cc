// SPDX-License-Identifier: MIT
// `jointbench critical` and `jointbench path` from the command line, against
// the closed form of data/scenes/euler_column.yaml: a clamped column, L = 1, EI1 = 1 (the weak
// axis), EA = GA = 1e4, an axial tip force 1. With EA = GA the Reissner correction
// P (1 - P/EA + P/GA) = pi^2 EI / (4 L^2) cancels: lambda_cr = pi^2 / 4 exactly; the midpoint
// rule is second order (4e-4 relative at N = 32).
//   * critical: exit 0, the JSON's critical_load_factor within 1e-3 of pi^2/4 and its mode
//     transverse (the tip's dr along the column's axis is small against the unit max-norm);
//   * path without imperfection: the straight path, stable (0 negative eigenvalues) below
//     lambda_cr and unstable with exactly one above it (the second mode, EI2 = 2, is at
//     2 lambda_cr); the file is written whole (no OUT.partial left);
//   * path with --imperfection: the buckled branch, the tip's lateral deflection small below
//     lambda_cr and of the order of the length at 1.42 lambda_cr (the elastica's 97-degree tip
//     rotation);
//   * failure paths: --steps 0 and a missing scene exit 2 with the key named; a scene without
//     compression has no critical load (exit 1, critical_load_factor null).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kColumn = JB_SOURCE_DIR "/data/scenes/euler_column.yaml";

int Jb(const std::string& args, std::string* err = nullptr) {
  const std::string err_file =
      ::testing::TempDir() + "jb_analysis_err_" + std::to_string(::getpid()) + ".txt";
  const int rc =
      std::system((std::string(JB_BINARY) + " " + args + " >/dev/null 2>" + err_file).c_str());
  if (err) {
    std::ifstream in(err_file);
    *err = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  std::remove(err_file.c_str());
  return WEXITSTATUS(rc);
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(AnalysisCli, CriticalLoadOfTheEulerColumn) {
  const std::string out = ::testing::TempDir() + "jb_critical.json";
  std::remove(out.c_str());
  ASSERT_EQ(Jb("critical " + kColumn + " --elements 32 --json " + out), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  const double exact = M_PI * M_PI / 4;
  EXPECT_NEAR(j["critical_load_factor"].get<double>(), exact, 1e-3 * exact);
  const auto& tip = j["mode"]["beams"][0]["dr"].back();
  EXPECT_LT(std::abs(tip[0].get<double>()), 0.1);  // axial part
  EXPECT_GT(std::hypot(tip[1].get<double>(), tip[2].get<double>()), 0.5);
}

TEST(AnalysisCli, PathReportsWhereTheStraightColumnLosesStability) {
  const std::string out = ::testing::TempDir() + "jb_path.csv";
  std::remove(out.c_str());
  ASSERT_EQ(Jb("path " + kColumn + " --elements 16 --to 3.5 --steps 5 --csv " + out), 0);
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  const auto rows = ReadCsv(out);
  ASSERT_EQ(rows.size(), 6u);
  const int lam = Column(rows[0], "lambda"), neg = Column(rows[0], "negative_eigenvalues"),
            stable = Column(rows[0], "stable");
  const double lambda_cr = M_PI * M_PI / 4;
  for (size_t r = 1; r < rows.size(); ++r) {
    const double l = std::stod(rows[r][lam]);
    EXPECT_NEAR(l, 0.7 * r, 1e-12);
    EXPECT_EQ(rows[r][neg], l < lambda_cr ? "0" : "1") << "lambda " << l;
    EXPECT_EQ(rows[r][stable], l < lambda_cr ? "1" : "0") << "lambda " << l;
  }
}

TEST(AnalysisCli, PathWithAnImperfectionFollowsTheBuckledBranch) {
  const std::string out = ::testing::TempDir() + "jb_path_imperfect.csv";
  std::remove(out.c_str());
  ASSERT_EQ(Jb("path " + kColumn +
               " --elements 16 --to 3.5 --steps 5 --imperfection 1e-3 "
               "--csv " +
               out),
            0);
  const auto rows = ReadCsv(out);
  ASSERT_EQ(rows.size(), 6u);
  const int y = Column(rows[0], "tip_y"), z = Column(rows[0], "tip_z");
  auto lateral = [&](size_t r) { return std::hypot(std::stod(rows[r][y]), std::stod(rows[r][z])); };
  EXPECT_LT(lateral(1), 0.05);  // lambda = 0.7: 0.28 lambda_cr
  EXPECT_GT(lateral(5), 0.3);   // lambda = 3.5: 1.42 lambda_cr, the elastica's large deflection
}

TEST(AnalysisCli, FailurePathsExitWithTheirCodes) {
  std::string err;
  EXPECT_EQ(Jb("path " + kColumn + " --to 1 --steps 0", &err), 2);
  EXPECT_NE(err.find("--steps"), std::string::npos) << err;
  EXPECT_EQ(Jb("critical /nonexistent/column.yaml", &err), 2);
  // Tension only: no load factor > 0 makes the tangent singular.
  const std::string out = ::testing::TempDir() + "jb_critical_none.json";
  std::remove(out.c_str());
  EXPECT_EQ(
      Jb("critical " JB_SOURCE_DIR "/data/scenes/prismatic_stop.yaml --elements 8 --json " + out),
      1);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["critical_load_factor"].is_null());
}

}  // namespace

namespace {

// `run --shard` and `--jobs` parsing: malformed values exit 2 naming the
// flag, before any run starts.
TEST(HarnessCli, ShardAndJobsAreValidated) {
  std::string err;
  for (const char* shard : {"3/2", "a/b", "1-2", "0/0"}) {
    EXPECT_EQ(
        Jb(std::string("run --quick --out ") + ::testing::TempDir() + "jb_shard --shard " + shard,
           &err),
        2)
        << shard;
    EXPECT_NE(err.find("--shard"), std::string::npos) << shard << ": " << err;
  }
  EXPECT_EQ(Jb(std::string("run --quick --out ") + ::testing::TempDir() + "jb_jobs --jobs 0", &err),
            2);
  EXPECT_NE(err.find("--jobs"), std::string::npos) << err;
}

// Dogleg and the explicit linear solvers of ceres-energy reach the tip of its default (LM,
// automatic linear solver) on two_link_pivot.yaml: the same minimum, to the tolerance.
TEST(HarnessCli, DoglegAndExplicitLinearSolversAgreeWithTheDefault) {
  const std::string scene = JB_SOURCE_DIR
      "/data/scenes/two_link_pivot.yaml --elements 8 "
      "--tolerance 1e-9 --solver ceres-energy ";
  auto tip = [&](const std::string& flags) {
    const std::string out = ::testing::TempDir() + "jb_ceres_variant.json";
    std::remove(out.c_str());
    EXPECT_EQ(Jb("solve " + scene + flags + " --json " + out), 0) << flags;
    std::ifstream in(out);
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& p = j["beams"][1]["tip"]["position"];
    return std::vector<double>{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
  };
  const std::vector<double> base = tip("");
  for (const char* flags :
       {"--trust-region dogleg", "--linear-solver dense-qr", "--linear-solver sparse-cholesky"}) {
    const std::vector<double> t = tip(flags);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t[i], base[i], 2e-8) << flags;
  }
}

}  // namespace
