// SPDX-License-Identifier: MIT
// The performance history: storage and its schema migration (bench/history/history_db.h), the
// series and regression flags (history_series.h), the page's DOM (history_report.h) and the
// command line. The page in a browser is tests/python/test_history_report.py.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>

#include "bench/harness/summary.h"
#include "bench/history/history_db.h"
#include "bench/history/history_report.h"
#include "bench/history/history_series.h"
#include "tests/bench/harness/runs_files.h"
#include "tests/support/shell.h"

namespace jb {
namespace {

using testing::FreshDir;
using testing::ReadText;
using testing::WriteRuns;
using testing::WriteText;

// A timed row: median t, spread [t_min, t_max] over `reps` repetitions.
RunRow Timed(const std::string& case_name, int elements, int index, double error, double t,
             double t_min, double t_max, int reps = 3) {
  RunRow r = testing::Row(case_name, elements, index, error, "converged", t);
  r.wall_seconds_min = t_min;
  r.wall_seconds_max = t_max;
  r.repetitions = reps;
  return r;
}

// A results folder: runs.csv and a run.json with the provenance of `revision`.
std::string ResultsFolder(const std::string& leaf, const std::vector<RunRow>& rows,
                          const std::string& revision, const std::string& start) {
  const std::string dir = FreshDir(leaf);
  WriteRuns(dir, rows);
  const nlohmann::json record = {{"format_version", 1},
                                 {"start_time", start},
                                 {"suite", {{"name", "synthetic"}}},
                                 {"provenance",
                                  {{"version", "0.1.0"},
                                   {"revision", revision},
                                   {"dirty", false},
                                   {"build_type", "Release"},
                                   {"compiler", "GNU"},
                                   {"flags", "-O2"},
                                   {"machine", "test-host"},
                                   {"date", start}}}};
  WriteText(dir + "/run.json", record.dump(2));
  return dir;
}

std::string DbPath() { return FreshDir("db") + "/history.sqlite"; }

TEST(HistoryDb, StoresRunsAndReadsThemBack) {
  const std::string db_path = DbPath();
  RunRow nan_error =
      Timed("case-b", 16, 1, std::numeric_limits<double>::quiet_NaN(), 2e-3, 1.9e-3, 2.2e-3);
  nan_error.status = "max_iterations";
  const std::string a = ResultsFolder(
      "a", {Timed("case-a", 8, 0, 1.25e-3, 1e-3, 0.9e-3, 1.2e-3), nan_error}, "aaaa1111", "d1");
  const std::string b =
      ResultsFolder("b", {Timed("case-a", 8, 0, 1.5e-3, 1e-3, 0.9e-3, 1.2e-3)}, "bbbb2222", "d2");
  {
    HistoryDb db(db_path);
    EXPECT_EQ(db.SchemaVersion(), kHistorySchemaVersion);
    EXPECT_EQ(db.AddResults(a), 1);
  }
  HistoryDb db(db_path);  // reopened: nothing migrates, the first run is there
  EXPECT_EQ(db.AddResults(b), 2);
  const std::vector<StoredRun> runs = db.Runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].revision, "aaaa1111");
  EXPECT_EQ(runs[0].date, "d1");
  EXPECT_EQ(runs[0].suite, "synthetic");
  EXPECT_EQ(runs[0].provenance["machine"], "test-host");
  ASSERT_EQ(runs[0].rows.size(), 2u);
  const RunRow& r = runs[0].rows[0];
  EXPECT_EQ(r.case_name, "case-a");
  EXPECT_EQ(r.elements, 8);
  EXPECT_EQ(r.error, 1.25e-3);  // 17 digits in runs.csv, a double in SQLite: exact
  EXPECT_EQ(r.wall_seconds_min, 0.9e-3);
  EXPECT_EQ(r.wall_seconds_max, 1.2e-3);
  EXPECT_EQ(r.repetitions, 3);
  EXPECT_TRUE(std::isnan(runs[0].rows[1].error));
  EXPECT_EQ(runs[0].rows[1].status, "max_iterations");
  EXPECT_EQ(runs[1].rows[0].error, 1.5e-3);
}

TEST(HistoryDb, MigratesAVersionOneFile) {
  const std::string db_path = DbPath();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, HistorySchemaV1Sql(), nullptr, nullptr, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw,
                         "INSERT INTO runs(id, added, source, suite, rows, version, revision, "
                         "dirty, date, provenance) VALUES(1, 'then', '/old', 'quick', 1, "
                         "'0.0.9', 'old0rev', 0, '2026-01-01', '{}');"
                         "INSERT INTO results(run_id, case_name, method, elements, tolerance, "
                         "status, iterations, error, wall_seconds, extrapolate, run_index) "
                         "VALUES(1, 'case-a', 'newton-rtr', 16, 1e-10, 'converged', 5, 2e-5, "
                         "0.004, 0, 3);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);

  HistoryDb db(db_path);
  EXPECT_EQ(db.SchemaVersion(), 2);
  const std::string now = ResultsFolder("now", {Timed("case-a", 16, 3, 2e-5, 3e-3, 2.8e-3, 3.3e-3)},
                                        "new0rev", "2026-02-01");
  EXPECT_EQ(db.AddResults(now), 2);
  const std::vector<StoredRun> runs = db.Runs();
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(runs[0].rows.size(), 1u);
  const RunRow& old_row = runs[0].rows[0];
  EXPECT_EQ(old_row.error, 2e-5);
  EXPECT_EQ(old_row.wall_seconds, 0.004);
  EXPECT_EQ(old_row.wall_seconds_min, 0.004);  // no spread stored in version 1
  EXPECT_EQ(old_row.wall_seconds_max, 0.004);
  EXPECT_EQ(old_row.repetitions, 1);
  EXPECT_EQ(runs[1].rows[0].wall_seconds_max, 3.3e-3);
  // The migrated row has one repetition: its time cannot be judged against the new one.
  const History h = BuildHistory(runs);
  ASSERT_EQ(h.cases.size(), 1u);
  const HistoryPoint& p = h.cases[0].levels[0].points[1];
  EXPECT_TRUE(p.reached);
  EXPECT_FALSE(p.judged);
}

TEST(HistoryDb, RefusesANewerSchemaAndForeignFiles) {
  const std::string newer = DbPath();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(newer.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "CREATE TABLE runs(id INTEGER); PRAGMA user_version = 99;", nullptr, nullptr,
               nullptr);
  sqlite3_close(raw);
  try {
    HistoryDb db(newer);
    FAIL() << "a version-99 file opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
  const std::string foreign = FreshDir("foreign") + "/other.sqlite";
  ASSERT_EQ(sqlite3_open(foreign.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "CREATE TABLE t(x);", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  EXPECT_THROW(HistoryDb db(foreign), std::runtime_error);
}

// An insert that fails inside the transaction (a trigger refuses one row of the second folder)
// leaves nothing of either folder; a folder stored again, or given twice, is refused.
TEST(HistoryDb, AFailedAddRollsBackEveryFolder) {
  const std::string db_path = DbPath();
  HistoryDb db(db_path);
  const std::string a = ResultsFolder("a", {Timed("c", 8, 0, 1e-3, 1, 1, 1)}, "r1", "d1");
  const std::string b = ResultsFolder(
      "b", {Timed("c", 8, 0, 1e-3, 1, 1, 1), Timed("poison", 8, 1, 1e-3, 1, 1, 1)}, "r2", "d2");
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db_path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw,
                           "CREATE TRIGGER refuse BEFORE INSERT ON results WHEN "
                           "NEW.case_name = 'poison' BEGIN SELECT RAISE(ABORT, 'refused'); END;",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  EXPECT_THROW(db.AddResults(std::vector<std::string>{a, b}), std::runtime_error);
  EXPECT_TRUE(db.Runs().empty());  // folder a's run and rows were rolled back too
  EXPECT_EQ(db.AddResults(a), 1);
  try {
    db.AddResults(a);
    FAIL() << "the same folder was stored twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already stored as run 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(db.AddResults(std::vector<std::string>{b, b}), std::runtime_error);
  EXPECT_EQ(db.Runs().size(), 1u);
}

// `history report` reads without writing: a read-only file of the current version, and a
// version-1 file left as it is (its rows read with no spread).
TEST(HistoryDb, ReadOnlyOpensNeitherWriteNorMigrate) {
  const std::string db_path = DbPath();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, HistorySchemaV1Sql(), nullptr, nullptr, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw,
                         "INSERT INTO runs(id, added, source, rows, date, provenance) VALUES(1, "
                         "'t', '/old', 1, 'd', '{}'); INSERT INTO results(run_id, case_name, "
                         "method, elements, tolerance, status, error, wall_seconds) VALUES(1, "
                         "'c', 'm', 8, 1e-10, 'converged', 1e-5, 0.5);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  std::filesystem::permissions(db_path, std::filesystem::perms::owner_read,
                               std::filesystem::perm_options::replace);
  {
    HistoryDb db(db_path, HistoryDb::Mode::kReadOnly);
    EXPECT_EQ(db.SchemaVersion(), 1);
    const std::vector<StoredRun> runs = db.Runs();
    ASSERT_EQ(runs.size(), 1u);
    ASSERT_EQ(runs[0].rows.size(), 1u);
    EXPECT_EQ(runs[0].rows[0].wall_seconds_max, 0.5);
    EXPECT_EQ(runs[0].rows[0].repetitions, 1);
  }
  std::filesystem::permissions(db_path, std::filesystem::perms::owner_all,
                               std::filesystem::perm_options::replace);
  EXPECT_EQ(HistoryDb(db_path, HistoryDb::Mode::kReadOnly).SchemaVersion(), 1);  // unmigrated
  EXPECT_THROW(HistoryDb(DbPath() + ".absent", HistoryDb::Mode::kReadOnly), std::runtime_error);
}

TEST(HistoryDb, ABadFolderStoresNothing) {
  const std::string db_path = DbPath();
  HistoryDb db(db_path);
  const std::string bad = ResultsFolder("bad", {Timed("c", 8, 0, 1e-3, 1, 1, 1)}, "r", "d");
  WriteText(bad + "/run.json", "{ not json");
  EXPECT_THROW(db.AddResults(bad), std::exception);
  const std::string no_csv = FreshDir("empty");
  try {
    db.AddResults(no_csv);
    FAIL() << "a folder without runs.csv was stored";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(db.Runs().empty());
}

// Four runs of one case, built so that each flag has one known answer:
//   run 1: N = 8 reaches 1e-4 (1.0 ms, [0.9, 1.1]); N = 16 reaches 1e-6 (4 ms, [3.8, 4.2])
//   run 2: 1e-4 slower ([1.5, 1.7] above 1.1); 1e-6 within the band ([4.1, 4.4] overlaps)
//   run 3: 1e-4 faster ([0.5, 0.6] below 1.5); N = 16's error 1e-6 -> 5e-5: 1e-6 lost, and
//          that row's error grew (above its floor 10 x 1e-10)
//   run 4: one repetition each: nothing judged
TEST(HistorySeries, FlagsTimesOutsideTheNoiseBandLostLevelsAndGrownErrors) {
  std::vector<StoredRun> runs(4);
  const double t8[4][3] = {{1e-3, 0.9e-3, 1.1e-3},
                           {1.6e-3, 1.5e-3, 1.7e-3},
                           {0.55e-3, 0.5e-3, 0.6e-3},
                           {2e-3, 2e-3, 2e-3}};
  const double e16[4] = {5e-7, 5e-7, 5e-5, 5e-5};
  for (int i = 0; i < 4; ++i) {
    runs[i].id = i + 1;
    runs[i].revision = "rev" + std::to_string(i + 1);
    const int reps = i == 3 ? 1 : 3;
    runs[i].rows = {
        Timed("c", 8, 0, 5e-5, t8[i][0], t8[i][1], t8[i][2], reps),
        Timed("c", 16, 1, e16[i], 4e-3, i == 1 ? 4.1e-3 : 3.8e-3, i == 1 ? 4.4e-3 : 4.2e-3, reps)};
  }
  const History h = BuildHistory(runs);
  ASSERT_EQ(h.cases.size(), 1u);
  const CaseHistory& c = h.cases[0];
  ASSERT_EQ(c.levels.size(), kAccuracyLevels.size());
  const LevelSeries& l4 = c.levels[0];  // 1e-4
  const LevelSeries& l6 = c.levels[1];  // 1e-6
  ASSERT_EQ(l4.points.size(), 4u);
  EXPECT_EQ(l4.points[0].cheapest.elements, 8);
  EXPECT_FALSE(l4.points[0].judged);  // nothing before it
  EXPECT_TRUE(l4.points[1].judged && l4.points[1].slower);
  EXPECT_TRUE(l4.points[2].faster && !l4.points[2].slower);
  EXPECT_FALSE(l4.points[3].judged);
  EXPECT_FALSE(l4.points[3].slower);
  EXPECT_TRUE(l6.points[1].judged);
  EXPECT_FALSE(l6.points[1].slower);
  EXPECT_FALSE(l6.points[1].faster);
  EXPECT_TRUE(l6.points[2].lost);
  EXPECT_FALSE(l6.points[3].lost);  // already lost at run 3
  for (size_t l = 2; l < c.levels.size(); ++l)
    for (const HistoryPoint& p : c.levels[l].points) EXPECT_FALSE(p.reached);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.rows[0].run, 2);
  EXPECT_TRUE(c.rows[0].error_grew);
  EXPECT_EQ(c.rows[0].now.elements, 16);
  EXPECT_EQ(c.slower, 1);
  EXPECT_EQ(c.lost, 1);
  EXPECT_EQ(h.Regressions(), 3);

  // The page's DOM, as history_report.h states it.
  const std::string html = HistoryHtml(h, "mem.sqlite");
  EXPECT_NE(html.find("data-regressions=\"3\""), std::string::npos);
  EXPECT_NE(html.find("<svg class=\"history-chart\" data-case=\"c\""), std::string::npos);
  EXPECT_NE(html.find("data-level=\"1e-04\" data-points=\"4\""), std::string::npos);
  EXPECT_NE(html.find("data-level=\"1e-06\" data-points=\"2\""), std::string::npos);
  EXPECT_NE(html.find("data-level=\"1e-08\" data-points=\"0\""), std::string::npos);
  const auto count = [&](const std::string& what) {
    const std::regex re(what);
    return std::distance(std::sregex_iterator(html.begin(), html.end(), re),
                         std::sregex_iterator());
  };
  EXPECT_EQ(count("class=\"point slower\""), 1);
  EXPECT_EQ(count("class=\"point faster\""), 1);
  EXPECT_EQ(count("<text class=\"lost\""), 1);
  EXPECT_EQ(count("<li class=\"accuracy\""), 1);        // listed at the top
  EXPECT_EQ(count("<li class=\"row-regression\""), 1);  // and under the case's chart
  EXPECT_EQ(count("(src|href)=|<link"), 0);             // nothing fetched: no CDN, no network
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(HistoryCli, AddTwiceThenReport) {
  const std::string dir = FreshDir("cli");
  const std::string a = ResultsFolder("ra", {Timed("c", 8, 0, 5e-5, 1e-3, 0.9e-3, 1.1e-3)}, "aaaa",
                                      "2026-12-01T00:00:00Z");
  const std::string b = ResultsFolder("rb", {Timed("c", 8, 0, 5e-5, 3e-3, 2.9e-3, 3.1e-3)}, "bbbb",
                                      "2026-12-02T00:00:00Z");
  const std::string db = dir + "/h/history.sqlite";  // its folder is created
  const std::string bin = JB_BINARY;
  auto [out1, rc1] = testing::Shell(bin + " history add " + a + " --db " + db);
  EXPECT_EQ(rc1, 0) << out1;
  EXPECT_NE(out1.find("stored as run 1"), std::string::npos) << out1;
  auto [out2, rc2] = testing::Shell(bin + " history add " + b + " --db " + db);
  EXPECT_EQ(rc2, 0) << out2;
  auto [out3, rc3] = testing::Shell(bin + " history report " + dir + "/page.html --db " + db);
  EXPECT_EQ(rc3, 0) << out3;
  EXPECT_NE(out3.find("2 run(s), 1 case(s), 1 regression(s)"), std::string::npos) << out3;
  EXPECT_NE(ReadText(dir + "/page.html").find("class=\"point slower\""), std::string::npos);
  auto [out4, rc4] = testing::Shell(bin + " history report " + dir + "/page.html --db " + db +
                                    " --fail-on-regression");
  EXPECT_EQ(rc4, 1) << out4;
  auto [out5, rc5] = testing::Shell(bin + " history add " + dir + " --db " + db);
  EXPECT_EQ(rc5, 2) << out5;  // a folder without runs.csv
  EXPECT_NE(out5.find("runs.csv"), std::string::npos) << out5;
  auto [out6, rc6] =
      testing::Shell(bin + " history report " + dir + "/p.html --db " + dir + "/none.sqlite");
  EXPECT_EQ(rc6, 2) << out6;
  EXPECT_FALSE(std::filesystem::exists(dir + "/none.sqlite"));
}

}  // namespace
}  // namespace jb
