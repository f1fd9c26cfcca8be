// SPDX-License-Identifier: MIT
#include "bench/history/history_series.h"

#include <algorithm>

#include "bench/harness/compare.h"
#include "bench/harness/summary.h"

namespace jb {
namespace {

std::vector<RunRow> RowsOfCase(const StoredRun& run, const std::string& case_name) {
  std::vector<RunRow> rows;
  for (const RunRow& r : run.rows)
    if (r.case_name == case_name) rows.push_back(r);
  // By index, as Summarize: the cheapest on a tie does not depend on the order rows were written.
  std::stable_sort(rows.begin(), rows.end(),
                   [](const RunRow& a, const RunRow& b) { return a.index < b.index; });
  return rows;
}

void JudgeTime(const HistoryPoint& previous, HistoryPoint* p) {
  if (!previous.reached || !p->reached) return;
  const RunRow& a = previous.cheapest;
  const RunRow& b = p->cheapest;
  p->judged = a.repetitions >= 2 && b.repetitions >= 2 && a.jobs == b.jobs;
  if (!p->judged) return;
  p->slower = b.wall_seconds_min > a.wall_seconds_max;
  p->faster = b.wall_seconds_max < a.wall_seconds_min;
}

}  // namespace

int History::Regressions() const {
  int n = 0;
  for (const CaseHistory& c : cases) n += c.Regressions();
  return n;
}

History BuildHistory(std::vector<StoredRun> runs) {
  History h;
  h.runs = std::move(runs);
  std::vector<std::string> names;
  for (const StoredRun& run : h.runs)
    for (const RunRow& r : run.rows)
      if (std::find(names.begin(), names.end(), r.case_name) == names.end())
        names.push_back(r.case_name);
  CompareOptions accuracy;  // compare's defaults: 10 % above the floor
  for (const std::string& name : names) {
    CaseHistory c;
    c.case_name = name;
    std::vector<std::vector<RunRow>> rows;
    for (int i = 0; i < static_cast<int>(h.runs.size()); ++i) {
      std::vector<RunRow> of_case = RowsOfCase(h.runs[i], name);
      if (of_case.empty()) continue;
      c.runs.push_back(i);
      rows.push_back(std::move(of_case));
    }
    for (double level : kAccuracyLevels) {
      LevelSeries s;
      s.level = level;
      for (size_t k = 0; k < c.runs.size(); ++k) {
        HistoryPoint p;
        p.run = c.runs[k];
        p.run_id = h.runs[p.run].id;
        if (const RunRow* best = CheapestRun(rows[k], name, level)) {
          p.reached = true;
          p.cheapest = *best;
        }
        if (k > 0) {
          const HistoryPoint& previous = s.points.back();
          JudgeTime(previous, &p);
          p.lost = previous.reached && !p.reached;
        }
        c.slower += p.slower;
        c.lost += p.lost;
        s.points.push_back(std::move(p));
      }
      c.levels.push_back(std::move(s));
    }
    for (size_t k = 1; k < c.runs.size(); ++k) {
      const Comparison cmp = CompareRuns(rows[k - 1], rows[k], accuracy);
      for (const RowComparison& rc : cmp.matched)
        if (rc.Regressed())
          c.rows.push_back(
              {c.runs[k], c.runs[k - 1], rc.base, rc.now, rc.error_grew, rc.lost_convergence});
    }
    h.cases.push_back(std::move(c));
  }
  return h;
}

}  // namespace jb
