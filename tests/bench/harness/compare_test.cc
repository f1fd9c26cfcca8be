// SPDX-License-Identifier: MIT
// `jointbench compare` (bench/harness/compare.h): accuracy and status regressions fail, a
// missing row fails, a new row and any time change do not; bad input exits 2 with FILE:LINE.
#include "bench/harness/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include "tests/bench/harness/runs_files.h"

namespace jb {
namespace {

using testing::FreshDir;
using testing::Row;
using testing::WriteRuns;

struct Outcome {
  int status;
  std::string out, err;
};

Outcome Compare(const std::string& base, const std::string& now, CompareOptions o = {}) {
  std::ostringstream out, err;
  const int status = RunCompare(base, now, o, out, err);
  return {status, out.str(), err.str()};
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Compare, ErrorGrowthTestFollowsTheThreshold) {
  const double f = ErrorFloor(0);  // the rounding floor only
  EXPECT_EQ(f, 1e-14);
  EXPECT_FALSE(ErrorGrew(1e-6, 1.09e-6, 0.1, f));
  EXPECT_TRUE(ErrorGrew(1e-6, 1.11e-6, 0.1, f));
  EXPECT_TRUE(ErrorGrew(1e-6, 1.11e-6, 0.05, f));
  EXPECT_FALSE(ErrorGrew(1e-6, 1.11e-6, 0.2, f));
  EXPECT_FALSE(ErrorGrew(1e-6, 1e-9, 0.0, f));  // an improvement
  EXPECT_FALSE(ErrorGrew(0.0, 5e-15, 0.1, f));  // below the rounding floor 1e-14
  EXPECT_TRUE(ErrorGrew(0.0, 2e-14, 0.1, f));
  EXPECT_TRUE(ErrorGrew(1e-6, kNaN, 0.1, f));  // NaN where BASE had a number
  EXPECT_FALSE(ErrorGrew(kNaN, kNaN, 0.1, f));
  EXPECT_FALSE(ErrorGrew(kNaN, 1e-3, 0.1, f));
}

TEST(Compare, ErrorFloorIsTenTolerancesAndTheRoundingFloor) {
  EXPECT_DOUBLE_EQ(ErrorFloor(1e-10), 1e-9);
  EXPECT_DOUBLE_EQ(ErrorFloor(1e-6), 1e-5);
  EXPECT_EQ(ErrorFloor(1e-16), 1e-14);  // the rounding floor below t = 1e-15
  EXPECT_EQ(ErrorFloor(kNaN), 1e-14);
  EXPECT_EQ(ErrorFloor(-1), 1e-14);
  // At t = 1e-10: below the floor 1e-9 every error is equal, above it the threshold applies to
  // max(base, floor).
  const double f = ErrorFloor(1e-10);
  EXPECT_FALSE(ErrorGrew(3e-15, 7e-15, 0.1, f));
  EXPECT_FALSE(ErrorGrew(1e-12, 1.1e-9, 0.1, f));  // 1.1e-9 <= 1.1 max(1e-12, 1e-9)
  EXPECT_TRUE(ErrorGrew(1e-12, 1.2e-9, 0.1, f));
  EXPECT_TRUE(ErrorGrew(1e-12, 2e-9, 0.1, f));
  EXPECT_TRUE(ErrorGrew(1e-4, 1.2e-4, 0.1, f));  // far above the floor: the threshold alone
}

// The rows of two machines: errors at rounding level that differ several times over, at a
// tolerance far above them, compare equal; a change above the floor still fails.
TEST(Compare, BelowTheFloorIsEqualAboveItRegresses) {
  auto row = [](const std::string& c, int n, int index, double error, double tolerance) {
    RunRow r = Row(c, n, index, error);
    r.tolerance = tolerance;
    return r;
  };
  const std::string base = WriteRuns(
      FreshDir("base"), {row("stop", 8, 0, 3e-15, 1e-10), row("stop", 16, 1, 2.7e-16, 1e-6),
                         row("pivot", 32, 2, 2.19e-6, 1e-6), row("arc", 8, 3, 1e-4, 1e-10)});
  const std::string other_machine = WriteRuns(
      FreshDir("other"), {row("stop", 8, 0, 7e-15, 1e-10), row("stop", 16, 1, 4.4e-7, 1e-6),
                          row("pivot", 32, 2, 3.46e-6, 1e-6), row("arc", 8, 3, 1.04e-4, 1e-10)});
  const Outcome same = Compare(base, other_machine);
  EXPECT_EQ(same.status, 0) << same.out;
  EXPECT_NE(same.out.find("0 regressed"), std::string::npos) << same.out;
  const std::string regressed = WriteRuns(
      FreshDir("regressed"), {row("stop", 8, 0, 5e-9, 1e-10), row("stop", 16, 1, 2e-5, 1e-6),
                              row("pivot", 32, 2, 3.46e-6, 1e-6), row("arc", 8, 3, 1.2e-4, 1e-10)});
  const Outcome r = Compare(base, regressed);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("3 regressed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("REGRESSED stop ceres-energy N=8 tol=1e-10: error 3.000e-15 -> 5.000e-09 "
                       "(above x1.1 the error floor 1e-09)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("REGRESSED stop ceres-energy N=16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("REGRESSED arc ceres-energy N=8"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("REGRESSED pivot"), std::string::npos) << r.out;
}

TEST(Compare, DetectsErrorGrowthBeyondTheThreshold) {
  const std::string base =
      WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 2.5e-5)});
  const std::string grew =
      WriteRuns(FreshDir("grew"), {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 3e-5)});
  const std::string same =
      WriteRuns(FreshDir("same"), {Row("roll_up", 8, 0, 1.05e-4), Row("roll_up", 16, 1, 2.5e-5)});
  const Outcome r = Compare(base, grew);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("REGRESSED roll_up ceres-energy N=16"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("REGRESSED roll_up ceres-energy N=8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("result: FAIL"), std::string::npos) << r.out;
  EXPECT_EQ(Compare(base, same).status, 0);  // +5 % is within the default 10 %
  CompareOptions strict;
  strict.error_threshold = 0.01;
  EXPECT_EQ(Compare(base, same, strict).status, 1);
  CompareOptions loose;
  loose.error_threshold = 0.5;
  EXPECT_EQ(Compare(base, grew, loose).status, 0);
}

TEST(Compare, NaNErrorInNewIsGrowth) {
  const std::string base = WriteRuns(FreshDir("base"), {Row("euler", 8, 0, 1e-3)});
  const std::string now = WriteRuns(FreshDir("new"), {Row("euler", 8, 0, kNaN)});
  const Comparison c =
      CompareRuns(ReadRunsCsv(base + "/runs.csv"), ReadRunsCsv(now + "/runs.csv"), {});
  ASSERT_EQ(c.matched.size(), 1u);
  EXPECT_TRUE(c.matched[0].error_grew);
  EXPECT_EQ(Compare(base, now).status, 1);
}

TEST(Compare, DetectsALostConvergence) {
  const std::string base = WriteRuns(
      FreshDir("base"), {Row("pivot", 8, 0, 1e-4), Row("pivot", 16, 1, 3e-5, "max_iterations")});
  // Same errors; row 0 stops converging, row 1 still does not converge (no loss).
  const std::string now = WriteRuns(FreshDir("new"), {Row("pivot", 8, 0, 1e-4, "max_iterations"),
                                                      Row("pivot", 16, 1, 3e-5, "failed")});
  const Comparison c =
      CompareRuns(ReadRunsCsv(base + "/runs.csv"), ReadRunsCsv(now + "/runs.csv"), {});
  EXPECT_EQ(c.convergence_losses, 1);
  EXPECT_EQ(c.error_regressions, 0);
  EXPECT_TRUE(c.matched[0].lost_convergence);
  EXPECT_FALSE(c.matched[1].Regressed());
  const Outcome r = Compare(base, now);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("status converged -> max_iterations"), std::string::npos) << r.out;
  // Gaining convergence is no regression.
  EXPECT_EQ(Compare(now, base).status, 0);
}

TEST(Compare, IgnoresATimeChangeButReportsIt) {
  const std::string base =
      WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4, "converged", 1.0),
                                   Row("roll_up", 16, 1, 2e-5, "converged", 2.0)});
  const std::string now =
      WriteRuns(FreshDir("new"), {Row("roll_up", 8, 0, 1e-4, "converged", 4.0),
                                  Row("roll_up", 16, 1, 2e-5, "converged", 2.2)});
  const Comparison c =
      CompareRuns(ReadRunsCsv(base + "/runs.csv"), ReadRunsCsv(now + "/runs.csv"), {});
  EXPECT_FALSE(c.Failed());
  EXPECT_EQ(c.matched[0].trend, TimeTrend::kSlower);
  EXPECT_EQ(c.matched[1].trend, TimeTrend::kNoise);  // 1.1 is within 1 + 0.25
  EXPECT_EQ(c.slower, 1);
  EXPECT_EQ(c.timed, 2);
  EXPECT_NEAR(c.geometric_mean_time_ratio, std::sqrt(4.0 * 1.1), 1e-12);
  const Outcome r = Compare(base, now);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("slower"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("geometric mean ratio NEW/BASE 2.098"), std::string::npos) << r.out;
  EXPECT_EQ(TrendOf(0.5, 0.25), TimeTrend::kFaster);
  EXPECT_EQ(TrendOf(0.0, 0.25), TimeTrend::kUnknown);
}

TEST(Compare, ReportsAMissingRowAsAFailureAndANewRowWithout) {
  const std::string base =
      WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 2e-5)});
  const std::string lost = WriteRuns(FreshDir("lost"), {Row("roll_up", 8, 0, 1e-4)});
  const std::string more = WriteRuns(
      FreshDir("more"),
      {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 2e-5), Row("roll_up", 32, 2, 5e-6)});
  const Outcome r = Compare(base, lost);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("MISSING   roll_up ceres-energy N=16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 missing in NEW"), std::string::npos) << r.out;
  const Outcome m = Compare(base, more);
  EXPECT_EQ(m.status, 0) << m.out;
  EXPECT_NE(m.out.find("ADDED     roll_up ceres-energy N=32"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("1 new in NEW"), std::string::npos) << m.out;
}

TEST(Compare, AcceptsRunsCsvFilesAsWellAsFolders) {
  const std::string base = WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4)});
  const std::string now = WriteRuns(FreshDir("new"), {Row("roll_up", 8, 0, 1e-2)});
  EXPECT_EQ(Compare(base + "/runs.csv", now).status, 1);
  EXPECT_EQ(Compare(base, now + "/runs.csv").status, 1);
}

TEST(Compare, BadInputExitsTwoWithFileAndLine) {
  const std::string base = WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4)});
  const std::string missing = FreshDir("gone") + "/nothing";
  Outcome r = Compare(base, missing);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind(missing + ":0: key 'NEW'", 0), 0u) << r.err;
  EXPECT_EQ(Compare(FreshDir("empty"), base).status, 2);  // a folder without runs.csv

  const std::string bad = FreshDir("bad");
  testing::WriteText(bad + "/runs.csv", RunCsvHeader() + "\n" +
                                            ToCsvLine(Row("roll_up", 8, 0, 1e-4)) + "\n" +
                                            "roll_up,ceres-energy,16\n" +
                                            ToCsvLine(Row("roll_up", 32, 2, 1e-4)) + "\n");
  r = Compare(base, bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(bad + "/runs.csv:3:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  CompareOptions o;
  o.time_noise = -1;
  r = Compare(base, base, o);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("key '--time-noise'"), std::string::npos) << r.err;
}

// The registered command, through the binary: exit status and output streams.
TEST(CompareCli, ExitStatusFollowsTheContract) {
  const std::string base = WriteRuns(FreshDir("base"), {Row("roll_up", 8, 0, 1e-4)});
  const std::string worse = WriteRuns(FreshDir("worse"), {Row("roll_up", 8, 0, 2e-4)});
  const std::string slower =
      WriteRuns(FreshDir("slower"), {Row("roll_up", 8, 0, 1e-4, "converged", 9.0)});
  const auto run = [](const std::string& args) {
    const std::string cmd = std::string(JB_BINARY) + " compare " + args + " >/dev/null 2>&1";
    return WEXITSTATUS(std::system(cmd.c_str()));
  };
  EXPECT_EQ(run(base + " " + slower), 0);
  EXPECT_EQ(run(base + " " + worse), 1);
  EXPECT_EQ(run(base + " " + worse + " --error-threshold 1.5"), 0);
  EXPECT_EQ(run(base + " " + base + "/nothing"), 2);
  EXPECT_EQ(run(base), 2);  // NEW is required
}

}  // namespace
}  // namespace jb
