// SPDX-License-Identifier: MIT
// What the history report shows, computed from the stored runs (pure; bench/history/
// history_db.h stores them, history_report.h draws this).
//
// Per case and accuracy level (kAccuracyLevels, bench/harness/summary.h), one point per stored
// run that has rows on the case, in the order the runs were added: the cheapest converged run
// whose error is at most the level (CheapestRun, the same choice as summary.txt), its median
// time and the spread [min, max] of its timed repetitions.
//
// Regressions, each point against the previous point of its series:
//   slower  the time's noise band is above the previous one: this run's fastest repetition is
//           slower than the previous run's slowest (wall_seconds_min > previous
//           wall_seconds_max). Judged only when both points have at least 2 repetitions (a
//           single repetition measures no noise) and ran with the same --jobs (times measured
//           on a shared machine are not compared with times measured alone); `judged` says so.
//   faster  the mirror image (reported, not a regression).
//   lost    the previous run reached the level and this one does not.
// And per row, against the same row (RunRow::Key: case, solver, elements, tolerance) of the
// previous run with rows on the case: the accuracy regressions of `jointbench compare`
// (bench/harness/compare.h: the error grew beyond 10 % above its floor max(10 tolerance,
// 1e-14), or the run no longer converges). Errors are reproducible, so their noise band is that
// floor.
#pragma once

#include <string>
#include <vector>

#include "bench/harness/run_row.h"
#include "bench/history/history_db.h"

namespace jb {

struct HistoryPoint {
  long run_id = 0;
  int run = 0;  // position of the run in History::runs
  bool reached = false;
  RunRow cheapest;  // when reached
  bool judged = false, slower = false, faster = false, lost = false;
};

struct LevelSeries {
  double level = 0;
  std::vector<HistoryPoint> points;  // one per run with rows on the case, in order
};

struct RowRegression {
  int run = 0;  // position in History::runs of the newer run
  int previous_run = 0;
  RunRow base, now;
  bool error_grew = false, lost_convergence = false;
};

struct CaseHistory {
  std::string case_name;
  std::vector<int> runs;            // positions in History::runs with rows on the case
  std::vector<LevelSeries> levels;  // one per kAccuracyLevels
  std::vector<RowRegression> rows;  // accuracy regressions, by run
  int slower = 0, lost = 0;         // time and level regressions over the series
  int Regressions() const { return slower + lost + static_cast<int>(rows.size()); }
};

struct History {
  std::vector<StoredRun> runs;     // as stored, in the order added
  std::vector<CaseHistory> cases;  // in order of first appearance
  int Regressions() const;
};

History BuildHistory(std::vector<StoredRun> runs);

}  // namespace jb
