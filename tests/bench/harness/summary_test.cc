// SPDX-License-Identifier: MIT
// The summary of a results folder (bench/harness/summary.h), against expectations by hand:
//   * ObservedOrder: errors C h^2 (h = 1/N) give order 2 to rounding, errors 1, 1/4, 1/32 at
//     N = 1, 2, 4 the least-squares order 2.5; a mesh at or below the floor is left out of the
//     fit (but listed); per N the row at the tightest converged tolerance; rows that did not
//     converge or have no error are ignored; the statuses exact, too_few_points and
//     no_converged_run;
//   * CheapestRun: the converged row of least time with error <= the level;
//   * Summarize and SummaryJson: rows in index order whatever the input order, the schema
//     (format_version, floor, levels, nulls);
//   * the committed tests/fixtures/results-small/summary.json is the summary of its runs.csv;
//   * `jointbench summary DIR` writes summary.txt and summary.json, and names a missing runs.csv.
#include "bench/harness/summary.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "tests/bench/harness/runs_files.h"

namespace jb {
namespace {

using testing::Row;

RunRow At(const std::string& c, const std::string& method, int n, double error,
          double tolerance = 1e-10, const std::string& status = "converged") {
  RunRow r = Row(c, n, 0, error, status);
  r.solver = method;
  r.tolerance = tolerance;
  return r;
}

TEST(Summary, ErrorsOfOrderTwoGiveOrderTwo) {
  const double c = 0.37;
  std::vector<RunRow> rows;
  for (int n : {4, 8, 16, 32}) rows.push_back(At("arc", "m", n, c / (double(n) * n)));
  rows.push_back(At("arc", "other", 4, 1.0));  // another method: not in the fit
  rows.push_back(At("arc", "other", 8, 1.0));
  const OrderEstimate e = ObservedOrder(rows, "arc", "m");
  EXPECT_EQ(e.status, OrderEstimate::Status::kFitted);
  EXPECT_NEAR(e.order, 2.0, 1e-12);
  EXPECT_EQ(e.points, 4);
  EXPECT_EQ(e.n_min, 4);
  EXPECT_EQ(e.n_max, 32);
  EXPECT_DOUBLE_EQ(e.max_error, c / 16);
  EXPECT_NEAR(ObservedOrder(rows, "arc", "other").order, 0.0, 1e-12);
}

TEST(Summary, OrderIsTheLeastSquaresSlope) {
  // log2 N = 0, 1, 2 against log2 error = 0, -2, -5: slope -5/2 (mean 1, -7/3; sum of
  // products of deviations (-1)(7/3) + (1)(-8/3) = -5, of squares 2).
  const std::vector<RunRow> rows = {At("arc", "m", 1, 1.0), At("arc", "m", 2, 0.25),
                                    At("arc", "m", 4, 1.0 / 32)};
  EXPECT_NEAR(ObservedOrder(rows, "arc", "m").order, 2.5, 1e-12);
}

TEST(Summary, MeshesAtTheFloorAreLeftOutOfTheFit) {
  std::vector<RunRow> rows;
  for (int n : {4, 8, 16}) rows.push_back(At("arc", "m", n, 1.0 / (double(n) * n)));
  rows.push_back(At("arc", "m", 32, kErrorFloor));        // at the floor: rounding
  rows.push_back(At("arc", "m", 64, 0.5 * kErrorFloor));  // below it
  const OrderEstimate e = ObservedOrder(rows, "arc", "m");
  EXPECT_EQ(e.status, OrderEstimate::Status::kFitted);
  EXPECT_NEAR(e.order, 2.0, 1e-12);  // with the two floor points the slope would be far off
  EXPECT_EQ(e.points, 3);
  EXPECT_EQ(e.n_max, 16);
  ASSERT_EQ(e.mesh_points.size(), 5u);
  EXPECT_TRUE(e.mesh_points[2].in_fit);
  EXPECT_FALSE(e.mesh_points[3].in_fit);
  EXPECT_FALSE(e.mesh_points[4].in_fit);
  EXPECT_EQ(e.mesh_points[4].elements, 64);
}

TEST(Summary, EachMeshAtItsTightestConvergedTolerance) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<RunRow> rows = {
      At("arc", "m", 8, 1.0 / 64, 1e-10),
      At("arc", "m", 8, 1e-9, 1e-6),  // looser: its smaller error is luck, not used
      At("arc", "m", 8, 1e-20, 1e-12, "max_iterations"),  // tighter, but not converged
      At("arc", "m", 16, 1.0 / 256, 1e-10),
      At("arc", "m", 16, nan, 1e-12),         // converged without an error: ignored
      At("arc", "m", 32, 1.0 / 1024, 1e-6)};  // the only tolerance at N = 32
  const OrderEstimate e = ObservedOrder(rows, "arc", "m");
  ASSERT_EQ(e.mesh_points.size(), 3u);
  EXPECT_DOUBLE_EQ(e.mesh_points[0].error, 1.0 / 64);
  EXPECT_DOUBLE_EQ(e.mesh_points[0].tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(e.mesh_points[1].tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(e.mesh_points[2].tolerance, 1e-6);
  EXPECT_NEAR(e.order, 2.0, 1e-12);
}

TEST(Summary, ExactTooFewAndNoConvergedRun) {
  const std::vector<RunRow> rows = {At("a", "exact", 8, 3e-16), At("a", "exact", 16, 0.0),
                                    At("a", "one", 8, 1e-4), At("a", "one", 16, 1e-13),
                                    At("a", "failed", 8, 1e-4, 1e-10, "max_iterations")};
  EXPECT_EQ(ObservedOrder(rows, "a", "exact").status, OrderEstimate::Status::kExact);
  EXPECT_DOUBLE_EQ(ObservedOrder(rows, "a", "exact").max_error, 3e-16);
  const OrderEstimate one = ObservedOrder(rows, "a", "one");
  EXPECT_EQ(one.status, OrderEstimate::Status::kTooFewPoints);
  EXPECT_EQ(one.points, 1);
  const OrderEstimate failed = ObservedOrder(rows, "a", "failed");
  EXPECT_EQ(failed.status, OrderEstimate::Status::kNoConvergedRun);
  EXPECT_TRUE(failed.mesh_points.empty());
  EXPECT_EQ(failed.max_error, -1);
}

TEST(Summary, CheapestRunIsTheConvergedRunOfLeastTimeAtTheLevel) {
  auto timed = [](const std::string& m, double error, double seconds,
                  const std::string& status = "converged") {
    RunRow r = At("arc", m, 8, error, 1e-10, status);
    r.wall_seconds = seconds;
    return r;
  };
  const std::vector<RunRow> rows = {timed("coarse", 1e-3, 1.0), timed("slow", 1e-7, 3.0),
                                    timed("fast", 1e-7, 2.0),
                                    timed("cheat", 1e-12, 0.1, "max_iterations")};
  EXPECT_EQ(CheapestRun(rows, "arc", 1e-2)->solver, "coarse");
  EXPECT_EQ(CheapestRun(rows, "arc", 1e-4)->solver, "fast");
  EXPECT_EQ(CheapestRun(rows, "arc", 1e-8), nullptr);
  EXPECT_EQ(CheapestRun(rows, "other", 1e-2), nullptr);
}

TEST(Summary, FloorAndLevels) {
  EXPECT_EQ(kErrorFloor, 1e-12);
  EXPECT_EQ(std::vector<double>(kAccuracyLevels.begin(), kAccuracyLevels.end()),
            (std::vector<double>{1e-4, 1e-6, 1e-8, 1e-10}));
}

TEST(Summary, JsonHoldsTheSchemaInIndexOrder) {
  // Written out of index order (as --jobs may): the summary is that of the index order.
  RunRow b8 = At("pure-bending-quarter", "b", 8, 1e-3);
  b8.index = 3;
  b8.wall_seconds = 0.5;
  RunRow a8 = At("pure-bending-quarter", "a", 8, 4e-3);
  a8.index = 0;
  a8.extrapolate_levels = 2;
  RunRow a16 = At("pure-bending-quarter", "a", 16, 1e-3);
  a16.index = 1;
  a16.extrapolate_levels = 2;
  RunRow s = At("scene.yaml", "b", 8, 1e-13);
  s.index = 2;
  const nlohmann::json j = SummaryJson(Summarize({b8, s, a16, a8}));
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_EQ(j["source"], (nlohmann::json{{"file", "runs.csv"}, {"rows", 4}}));
  EXPECT_EQ(j["error_floor"], 1e-12);
  EXPECT_EQ(j["accuracy_levels"], (nlohmann::json{1e-4, 1e-6, 1e-8, 1e-10}));
  EXPECT_EQ(j["methods"], (nlohmann::json{"a", "b"}));
  ASSERT_EQ(j["cases"].size(), 2u);
  const nlohmann::json& pb = j["cases"][0];
  EXPECT_EQ(pb["case"], "pure-bending-quarter");
  EXPECT_EQ(pb["expected_order"], 2.0);
  ASSERT_EQ(pb["orders"].size(), 2u);
  const nlohmann::json& a = pb["orders"][0];
  EXPECT_EQ(a["method"], "a");
  EXPECT_EQ(a["extrapolate"], true);
  EXPECT_EQ(a["status"], "fitted");
  EXPECT_NEAR(a["order"].get<double>(), 2.0, 1e-12);  // 4e-3 -> 1e-3 from N = 8 to 16
  EXPECT_EQ(a["fit_points"], 2);
  EXPECT_EQ(a["n_min"], 8);
  EXPECT_EQ(a["n_max"], 16);
  EXPECT_EQ(a["max_error"], 4e-3);
  EXPECT_EQ(a["points"][1], (nlohmann::json{{"elements", 16},
                                            {"tolerance", 1e-10},
                                            {"error", 1e-3},
                                            {"in_fit", true},
                                            {"index", 1}}));
  const nlohmann::json& b = pb["orders"][1];
  EXPECT_EQ(b["status"], "too_few_points");
  EXPECT_TRUE(b["order"].is_null());
  ASSERT_EQ(pb["cheapest"].size(), 4u);
  EXPECT_EQ(pb["cheapest"][0]["level"], 1e-4);
  EXPECT_TRUE(pb["cheapest"][0]["run"].is_null());  // 1e-3 is the best
  // The scene (no registered case): no expected order; exact at the floor, no fit range.
  const nlohmann::json& sc = j["cases"][1];
  EXPECT_EQ(sc["case"], "scene.yaml");
  EXPECT_TRUE(sc["expected_order"].is_null());
  EXPECT_EQ(sc["orders"][0]["status"], "exact");
  EXPECT_TRUE(sc["orders"][0]["n_min"].is_null());
  EXPECT_EQ(sc["cheapest"][3]["run"]["method"], "b");
  EXPECT_EQ(sc["cheapest"][3]["run"]["index"], 2);
}

TEST(Summary, ATieInTimeGoesToTheFirstRunByIndex) {
  RunRow late = At("arc", "late", 8, 1e-5);
  late.index = 5;
  RunRow early = At("arc", "early", 8, 1e-5);
  early.index = 2;
  const Summary s = Summarize({late, early});
  ASSERT_TRUE(s.cases[0].cheapest[0].run.has_value());
  EXPECT_EQ(s.cases[0].cheapest[0].run->solver, "early");
  EXPECT_EQ(s.methods, (std::vector<std::string>{"early", "late"}));
}

TEST(Summary, CommittedFixtureIsTheSummaryOfItsRuns) {
  const std::string dir = std::string(JB_SOURCE_DIR) + "/tests/fixtures/results-small";
  const nlohmann::json committed = nlohmann::json::parse(testing::ReadText(dir + "/summary.json"));
  const std::vector<RunRow> rows = ReadRunsCsv(dir + "/runs.csv");
  EXPECT_EQ(committed, SummaryJson(Summarize(rows)))
      << "regenerate with: jointbench summary tests/fixtures/results-small";
  EXPECT_EQ(testing::ReadText(dir + "/summary.txt"), SummaryTable(rows));
}

TEST(Summary, CommandWritesBothFilesAndNamesAMissingRunsCsv) {
  const std::string dir = testing::FreshDir("results");
  const std::vector<RunRow> rows = {At("pure-bending-quarter", "m", 8, 1.0 / 64),
                                    At("pure-bending-quarter", "m", 16, 1.0 / 256)};
  testing::WriteRuns(dir, rows);
  const std::string cmd = std::string(JB_BINARY) + " summary " + dir + " >" + dir + "/out.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(nlohmann::json::parse(testing::ReadText(dir + "/summary.json")),
            SummaryJson(Summarize(ReadRunsCsv(dir + "/runs.csv"))));
  EXPECT_EQ(testing::ReadText(dir + "/summary.txt"), testing::ReadText(dir + "/out.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json.tmp"));

  const std::string empty = testing::FreshDir("empty");
  const std::string bad = std::string(JB_BINARY) + " summary " + empty + " 2>" + empty + "/err";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  EXPECT_NE(testing::ReadText(empty + "/err").find(empty + "/runs.csv:0:"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(empty + "/summary.json"));
}

}  // namespace
}  // namespace jb
