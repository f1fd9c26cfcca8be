// SPDX-License-Identifier: MIT
// The work-precision race (bench/harness/race.h, `jointbench race`):
//   * RaceTable takes, per case and level, the converged run of least time with error <= the
//     level, and the reference's least time at that level (rows built here, answers by hand);
//   * the committed reference file reads, and a malformed one is an InputError naming it;
//   * RaceSuite's methods are every solver x kinematics x extrapolation, each label unique;
//   * `jointbench race --quick` writes race.md equal to RaceTable of its own runs.csv, one row
//     per case and accuracy level of its summary.json, and figures.py --reference draws
//     race.pdf|png; with the helicoidal kinematics (exact for a circle of constant curvature)
//     the roll-up reaches 1e-10 at N = 1, so that level has a winner (which one depends on the
//     machine's timings and is not asserted).
#include "bench/harness/race.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "bench/harness/run_row.h"
#include "models/scene/scene_error.h"

namespace jb {
namespace {

RunRow Row(const std::string& c, const std::string& solver, double error, double seconds,
           const std::string& status = "converged") {
  RunRow r;
  r.case_name = c;
  r.solver = solver;
  r.elements = 8;
  r.tolerance = 1e-9;
  r.status = status;
  r.error = error;
  r.wall_seconds = seconds;
  return r;
}

std::string Line(const std::string& table, const std::string& start) {
  const size_t at = table.find(start);
  if (at == std::string::npos) return "";
  return table.substr(at, table.find('\n', at) - at);
}

TEST(Race, TableTakesTheCheapestConvergedRunPerLevel) {
  const std::vector<RunRow> rows = {Row("arc", "slow", 1e-9, 4e-3), Row("arc", "fast", 5e-5, 1e-3),
                                    Row("arc", "cheater", 1e-12, 1e-4, "max_iterations"),
                                    Row("arc", "medium", 1e-7, 2e-3)};
  ReferencePoints ref;
  ref.name = "Ref";
  ref.cases["arc"] = {{5e-5, 6e-3}, {2e-7, 12e-3}, {1e-9, 40e-3}};
  const std::string t = RaceTable(rows, ref);
  EXPECT_EQ(Line(t, "| arc | 1e-04"), "| arc | 1e-04 | fast | 8 | 1e-09 | 1 ms | 6 ms | 6 |");
  EXPECT_EQ(Line(t, "| arc | 1e-06"), "| arc | 1e-06 | medium | 8 | 1e-09 | 2 ms | 12 ms | 6 |");
  EXPECT_EQ(Line(t, "| arc | 1e-08"), "| arc | 1e-08 | slow | 8 | 1e-09 | 4 ms | 40 ms | 10 |");
  EXPECT_EQ(Line(t, "| arc | 1e-10"), "| arc | 1e-10 | (none) | | | | — | — |");
}

TEST(Race, ReadsTheCommittedReferenceAndRejectsAMalformedOne) {
  const ReferencePoints ref =
      ReadReferencePoints(std::string(JB_SOURCE_DIR) + "/data/reference/beamdyn.json");
  EXPECT_EQ(ref.name, "BeamDyn");
  ASSERT_EQ(ref.cases.at("curved-cantilever-45-600-ks").size(), 5u);
  EXPECT_DOUBLE_EQ(ref.cases.at("curved-cantilever-45-600-ks")[3].seconds, 69e-3);
  EXPECT_EQ(ref.cases.at("pure-bending-72").size(), 3u);
  const std::string bad = ::testing::TempDir() + "jb_bad_reference.json";
  std::ofstream(bad) << R"({"name": "x", "cases": {"arc": [{"error": -1, "seconds": 1}]}})";
  try {
    ReadReferencePoints(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(Race, SuiteHasEveryMethodOnce) {
  for (bool quick : {true, false}) {
    const Suite s = RaceSuite(quick);
    std::set<std::string> labels;
    for (const SuiteSolver& ss : s.solvers) labels.insert(ss.label);
    EXPECT_EQ(labels.size(), s.solvers.size());
    EXPECT_EQ(s.solvers.size(), quick ? 12u : 30u);  // x 2 kinematics x {none, 2, 3 levels}
    EXPECT_TRUE(labels.count("newton-rtr+helicoidal+extrapolate"));
    EXPECT_TRUE(labels.count("newton-rtr+helicoidal+extrapolate3"));
    EXPECT_EQ(s.cases.size(), 4u);
  }
}

TEST(Race, QuickRaceWritesItsTableAndFigure) {
  const std::string out = ::testing::TempDir() + "jb_race_quick";
  std::filesystem::remove_all(out);
  const std::string cmd =
      std::string(JB_BINARY) + " race --quick --out " + out + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out + "/race.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const ReferencePoints ref = ReadReferencePoints(out + "/reference.json");
  EXPECT_EQ(md, RaceTable(ReadRunsCsv(out + "/runs.csv"), ref));
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  for (const auto& c : summary["cases"])
    for (const auto& at : c["cheapest"]) {
      char level[16];
      std::snprintf(level, sizeof level, "%.0e", at["level"].get<double>());
      const std::string line = Line(md, "| " + c["case"].get<std::string>() + " | " + level + " |");
      ASSERT_NE(line, "") << level;
      if (!at["run"].is_null())
        EXPECT_NE(line.find(" | " + at["run"]["method"].get<std::string>() + " | " +
                            std::to_string(at["run"]["elements"].get<int>()) + " | "),
                  std::string::npos)
            << line;
    }
  EXPECT_TRUE(std::filesystem::exists(out + "/figures/race.pdf"));
  EXPECT_TRUE(std::filesystem::exists(out + "/figures/race.png"));
  // Which method wins a level depends on the machine's timings (the choice itself is tested on
  // fixed rows above); what does not: the helicoidal kinematics is exact for the circle, so
  // newton-rtr+helicoidal reaches 1e-10 at N = 1, and so the level has a winner.
  bool exact_at_one = false;
  for (const RunRow& r : ReadRunsCsv(out + "/runs.csv"))
    if (r.case_name == "pure-bending-72" && r.solver == "newton-rtr+helicoidal" &&
        r.elements == 1 && r.Converged() && r.error <= 1e-10)
      exact_at_one = true;
  EXPECT_TRUE(exact_at_one);
  const std::string winner = Line(md, "| pure-bending-72 | 1e-10 |");
  EXPECT_NE(winner, "") << md;
  EXPECT_EQ(winner.find("(none)"), std::string::npos) << winner;
}

}  // namespace
}  // namespace jb
