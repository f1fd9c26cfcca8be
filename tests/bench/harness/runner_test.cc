// SPDX-License-Identifier: MIT
// The harness: records (run.json with its format_version, the summary files of the rows),
// reproducibility, shards, resume, and suite files in the scene files' error style.
#include "bench/harness/runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "bench/harness/build_info.h"
#include "bench/harness/merge.h"
#include "bench/harness/run_record.h"
#include "bench/harness/suite.h"
#include "bench/harness/summary.h"
#include "bench/verify/manufactured.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"

namespace jb {
namespace {

Suite TinySuite() {
  Suite s;
  s.name = "tiny";
  s.cases = {"pure-bending-quarter", "euler-column"};
  SuiteSolver ss{"ceres-energy", "ceres-energy", {}, 1 << 30};
  s.solvers = {ss};
  s.meshes = {8, 16};
  s.tolerances = {1e-6, 1e-8};
  s.repetitions = 2;
  s.warmup = true;
  return s;
}

std::string TempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "jb_runner_" + name;
  std::filesystem::remove_all(d);
  return d;
}

void ExpectSameAccuracy(const RunRow& a, const RunRow& b) {
  EXPECT_EQ(a.Key(), b.Key());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.error, b.error) << a.Key();
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(a.energy_evaluations, b.energy_evaluations);
}

TEST(Runner, WritesRowsAndRecordAndIsReproducible) {
  RunnerOptions o;
  o.out_dir = TempDir("a");
  const RunnerResult r1 = RunSuite(TinySuite(), o);
  ASSERT_EQ(r1.rows.size(), 8u);
  for (const RunRow& row : r1.rows) {
    EXPECT_EQ(row.repetitions, 2);
    EXPECT_LE(row.wall_seconds_min, row.wall_seconds);
    EXPECT_LE(row.wall_seconds, row.wall_seconds_max);
  }
  std::ifstream in(o.out_dir + "/run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format_version"], kRunRecordFormatVersion);
  EXPECT_EQ(kRunRecordFormatVersion, 1);
  for (const char* k :
       {"machine", "compiler", "libraries", "git", "provenance", "start_time", "end_time", "suite"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"ceres", "eigen", "gsl", "yaml-cpp"})
    EXPECT_TRUE(j["libraries"].contains(k)) << k;
  EXPECT_TRUE(j["git"].contains("dirty"));
  // The revision the binary was built from (bench/harness/build_info.h), also in provenance.
  EXPECT_EQ(j["git"]["revision"], BuildRevision());
  EXPECT_EQ(j["provenance"]["revision"], BuildRevision());
  EXPECT_EQ(j["provenance"]["version"], JB_VERSION);
  EXPECT_FALSE(j["end_time"].is_null());
  o.out_dir = TempDir("b");
  o.jobs = 2;  // parallel runs give the same accuracy columns
  const RunnerResult r2 = RunSuite(TinySuite(), o);
  ASSERT_EQ(r2.rows.size(), r1.rows.size());
  for (size_t i = 0; i < r1.rows.size(); ++i) ExpectSameAccuracy(r1.rows[i], r2.rows[i]);
  EXPECT_EQ(r2.rows[0].jobs, 2);
}

// A suite solver entry with `extrapolate: true` gives its own rows (label "+extrapolate",
// columns extrapolate = 1, extrapolate_levels = 2), with the error of the extrapolated state,
// far below the plain row's at the same N, and the time of both solves; `extrapolate: 3` rows
// (label "+extrapolate3", levels 3) are more accurate again. runs.csv reads back with the
// columns; a file of the 19 earlier columns still reads (no extrapolation), one of 22 (before
// extrapolate_levels) reads its extrapolate = 1 as two levels.
// `extrapolate:` takes any YAML boolean, 2 or 3; anything else is an error at its key.
TEST(Runner, ExtrapolateKeyTakesABooleanOrALevelCount) {
  auto levels = [](const std::string& value) {
    return ReadSuiteString(
               "name: x\ncases: [pure-bending-quarter]\nsolvers: [{name: newton-rtr, "
               "extrapolate: " +
                   value + "}]\nmeshes: [4]\ntolerances: [1.0e-8]\n",
               "x.yaml")
        .solvers[0]
        .extrapolate_levels;
  };
  EXPECT_EQ(levels("true"), 2);
  EXPECT_EQ(levels("yes"), 2);
  EXPECT_EQ(levels("True"), 2);
  EXPECT_EQ(levels("2"), 2);
  EXPECT_EQ(levels("3"), 3);
  EXPECT_EQ(levels("false"), 0);
  EXPECT_EQ(levels("off"), 0);
  EXPECT_THROW(levels("4"), InputError);
  EXPECT_THROW(levels("1"), InputError);
}

TEST(Runner, ExtrapolatedRowsAreTheirOwnAndReadBack) {
  const Suite s = ReadSuiteString(
      "name: x\ncases: [pure-bending-quarter]\nsolvers: [newton-rtr, {name: newton-rtr, "
      "extrapolate: true}, {name: newton-rtr, extrapolate: 3}]\nmeshes: [16]\n"
      "tolerances: [1.0e-12]\n",
      "x.yaml");
  ASSERT_EQ(s.solvers.size(), 3u);
  EXPECT_EQ(s.solvers[1].label, "newton-rtr+extrapolate");
  EXPECT_EQ(s.solvers[2].label, "newton-rtr+extrapolate3");
  RunnerOptions o;
  o.out_dir = TempDir("extrapolate");
  const RunnerResult r = RunSuite(s, o);
  ASSERT_EQ(r.rows.size(), 3u);
  std::map<int, RunRow> by_levels;
  for (const RunRow& row : r.rows) by_levels[row.extrapolate_levels] = row;
  ASSERT_EQ(by_levels.size(), 3u);
  const RunRow &plain = by_levels[0], &extra = by_levels[2], &extra3 = by_levels[3];
  EXPECT_EQ(extra.solver, "newton-rtr+extrapolate");
  EXPECT_EQ(extra.status, "converged");
  EXPECT_EQ(extra3.status, "converged");
  EXPECT_LT(extra.error, 1e-3 * plain.error);
  EXPECT_LT(extra3.error, 1e-2 * extra.error);
  EXPECT_GT(extra.iterations, plain.iterations);   // both solves
  EXPECT_GT(extra3.iterations, extra.iterations);  // three
  const std::vector<RunRow> back = ReadRunsCsv(o.out_dir + "/runs.csv");
  ASSERT_EQ(back.size(), 3u);
  int levels = 0;
  for (const RunRow& row : back) levels += row.extrapolate_levels;
  EXPECT_EQ(levels, 5);
  auto cut = [](const std::string& line, int columns) {
    size_t at = 0;
    for (int i = 0; i < columns; ++i) at = line.find(',', at) + 1;
    return line.substr(0, at - 1);
  };
  const std::string old = o.out_dir + "/old.csv";
  for (int columns : {19, 22}) {
    {
      std::ofstream f(old);
      f << cut(RunCsvHeader(), columns) << "\n"
        << cut(ToCsvLine(plain), columns) << "\n"
        << cut(ToCsvLine(extra), columns) << "\n";
    }
    const std::vector<RunRow> old_rows = ReadRunsCsv(old);
    ASSERT_EQ(old_rows.size(), 2u);
    EXPECT_EQ(old_rows[0].extrapolate_levels, 0);
    EXPECT_EQ(old_rows[1].extrapolate_levels, columns > 19 ? 2 : 0) << columns;
    EXPECT_EQ(old_rows[0].error, plain.error);
  }
}

// A scene row's error is its tip against the scene's shooting reference (scene_reference:
// shooting), extrapolated rows included: the extrapolated tip, at order 4 where the plain
// solves show order 2.
TEST(Runner, SceneRowsAgainstTheShootingReferenceIncludingExtrapolatedOnes) {
  const Suite s = ReadSuiteString(
      "name: x\nscenes: [" JB_SOURCE_DIR
      "/data/scenes/two_link_pivot.yaml]\n"
      "scene_reference: shooting\nsolvers: [newton-rtr, {name: newton-rtr, extrapolate: true}]\n"
      "meshes: [8, 16]\ntolerances: [1.0e-12]\n",
      "x.yaml");
  RunnerOptions o;
  o.out_dir = TempDir("scene_reference");
  const RunnerResult r = RunSuite(s, o);
  ASSERT_EQ(r.rows.size(), 4u);
  double plain[2] = {0, 0}, extra[2] = {0, 0};
  for (const RunRow& row : r.rows) {
    ASSERT_EQ(row.status, "converged") << row.Key();
    ASSERT_TRUE(std::isfinite(row.error)) << row.Key();
    (row.extrapolate_levels ? extra : plain)[row.elements == 8 ? 0 : 1] = row.error;
  }
  const double order = std::log2(plain[0] / plain[1]);
  EXPECT_NEAR(order, 2.0, 0.2) << plain[0] << " " << plain[1];
  EXPECT_LT(extra[1], 0.1 * plain[1]);
  EXPECT_LT(extra[1], extra[0]);
}

TEST(Runner, ShardsPartitionTheSuiteAndResumeSkipsFinishedRows) {
  RunnerOptions o;
  o.out_dir = TempDir("full");
  const RunnerResult full = RunSuite(TinySuite(), o);
  std::vector<RunRow> shards;
  for (int i = 0; i < 3; ++i) {
    RunnerOptions os;
    os.out_dir = TempDir("shard" + std::to_string(i));
    os.shard_index = i;
    os.shard_count = 3;
    const RunnerResult r = RunSuite(TinySuite(), os);
    for (const RunRow& row : r.rows) EXPECT_EQ(row.index % 3, i);
    shards.insert(shards.end(), r.rows.begin(), r.rows.end());
  }
  // `jointbench merge` of the shard folders equals the unsharded run in every accuracy column.
  const std::string merged = TempDir("merged");
  MergeShards(merged,
              {::testing::TempDir() + "jb_runner_shard0", ::testing::TempDir() + "jb_runner_shard1",
               ::testing::TempDir() + "jb_runner_shard2"},
              MergeOptions{});
  const std::vector<RunRow> m = ReadRunsCsv(merged + "/runs.csv");
  ASSERT_EQ(m.size(), full.rows.size());
  for (size_t i = 0; i < m.size(); ++i) ExpectSameAccuracy(m[i], full.rows[i]);
  // Resume shard 0's folder with the whole suite: its rows are skipped, the rest run.
  RunnerOptions orr;
  orr.out_dir = ::testing::TempDir() + "jb_runner_shard0";
  orr.resume = true;
  const RunnerResult resumed = RunSuite(TinySuite(), orr);
  EXPECT_EQ(resumed.skipped, 3);  // indices 0, 3, 6
  EXPECT_EQ(resumed.executed, 5);
  ASSERT_EQ(resumed.rows.size(), full.rows.size());
  for (size_t i = 0; i < full.rows.size(); ++i) ExpectSameAccuracy(resumed.rows[i], full.rows[i]);
}

TEST(Runner, WritesTheSummaryOfItsRows) {
  RunnerOptions o;
  o.out_dir = TempDir("summary");
  const RunnerResult r = RunSuite(TinySuite(), o);
  const OrderEstimate e = ObservedOrder(r.rows, "pure-bending-quarter", "ceres-energy");
  EXPECT_EQ(e.points, 2);
  EXPECT_NEAR(e.order, 2.0, 0.2);  // the midpoint rule
  const std::string table = SummaryTable(r.rows);
  EXPECT_NE(table.find("pure-bending-quarter"), std::string::npos);
  EXPECT_NE(table.find("observed order"), std::string::npos);
  std::ifstream txt(o.out_dir + "/summary.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(txt), {}), table);
  std::ifstream json(o.out_dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j, SummaryJson(Summarize(r.rows)));
  EXPECT_EQ(j["source"]["rows"], 8);
  EXPECT_EQ(j["cases"][0]["orders"][0]["fit_points"], 2);
}

TEST(Suite, FileErrorsNameFileLineAndKey) {
  const std::string ok = "name: s\ncases: [euler-column]\nmeshes: [8]\ntolerances: [1.0e-6]\n";
  EXPECT_EQ(ReadSuiteString(ok, "s.yaml").cases.size(), 1u);
  auto expect_error = [](const std::string& text, int line, const std::string& key) {
    try {
      ReadSuiteString(text, "s.yaml");
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "s.yaml");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  expect_error(ok + "bogus: 1\n", 5, "bogus");
  expect_error("name: s\ncases: [no-such-case]\nmeshes: [8]\ntolerances: [1.0e-6]\n", 2,
               "cases[0]");
  expect_error("name: s\ncases: all\nmeshes: [8, -2]\ntolerances: [1.0e-6]\n", 3, "meshes[1]");
  expect_error("name: s\ncases: all\nmeshes: [8]\ntolerances: [0.0]\n", 4, "tolerances[0]");
  expect_error("name: s\ncases: all\nsolvers: [nope]\nmeshes: [8]\ntolerances: [1.0e-6]\n", 3,
               "solvers[0]");
  expect_error("name: s\ncases: all\ntolerances: [1.0e-6]\n", 1, "meshes");
}

TEST(Suite, ExpansionIsDeterministicAndHonoursMeshCaps) {
  Suite s = TinySuite();
  s.solvers[0].max_elements = 8;
  const auto runs = ExpandSuite(s);
  ASSERT_EQ(runs.size(), 4u);
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, int(i));
    EXPECT_EQ(runs[i].elements, 8);
  }
}

// A suite's `verify` entry: one row per (scene, solver, N, tolerance), the error that of the
// manufactured solution at N (bench/verify/manufactured.h, the same number `jointbench verify`
// prints for that mesh), and the summary fits its order: 2 for the plain rows, 4 extrapolated.
TEST(Runner, VerifyEntriesGiveRowsAndOrdersInTheSummary) {
  const std::string scene = JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml";
  const Suite suite = ReadSuiteString("name: v\nverify: [" + scene +
                                          "]\nsolvers: [newton-rtr, {name: newton-rtr, "
                                          "extrapolate: true}]\nmeshes: [8, 16, 32]\n"
                                          "tolerances: [1.0e-12]\n",
                                      "v.yaml");
  RunnerOptions o;
  o.out_dir = TempDir("verify");
  const RunnerResult r = RunSuite(suite, o);
  ASSERT_EQ(r.rows.size(), 6u);
  VerifyOptions vo;
  vo.elements = {16};
  SolverOptions so;
  so.tolerance = 1e-12;
  const VerifyResult direct = Verify(ReadSceneFile(scene), *MakeSolver("newton-rtr"), so, vo);
  for (const RunRow& row : r.rows) {
    EXPECT_EQ(row.case_name, std::string(kVerifyPrefix) + scene);
    EXPECT_EQ(row.status, "converged") << row.Key();
    if (row.elements == 16 && !row.extrapolate_levels)
      EXPECT_EQ(row.error, direct.levels[0].position_error);
  }
  const Summary sm = Summarize(r.rows);
  ASSERT_EQ(sm.cases.size(), 1u);
  EXPECT_EQ(sm.cases[0].expected_order, 2.0);
  ASSERT_EQ(sm.cases[0].methods.size(), 2u);
  for (const MethodSummary& m : sm.cases[0].methods) {
    SCOPED_TRACE(m.method);
    ASSERT_EQ(m.order.status, OrderEstimate::Status::kFitted);
    EXPECT_NEAR(m.order.order, m.extrapolate ? 4.0 : 2.0, m.extrapolate ? 0.3 : 0.05);
  }
}

}  // namespace
}  // namespace jb
