// SPDX-License-Identifier: MIT
// The summary of a results folder: per case, the observed order of convergence of each method
// and the cheapest converged run at each accuracy level. It is computed here and only here,
// and written beside runs.csv as DIR/summary.json (for programs: paper/ reads it and computes
// none of it again) and DIR/summary.txt (the same numbers for people). `jointbench run`,
// `race` and the Python module's run_suite write both at the end of a suite (RunSuite),
// `jointbench merge` for the merged rows, and `jointbench summary DIR` regenerates them from
// DIR/runs.csv (folders written before summary.json existed).
//
// A method is a value of runs.csv's `solver` column: the solver's label, which carries its
// options, +KINEMATICS and +extrapolate (bench/harness/suite.h).
//
// Observed order of (case, method): per mesh N, the converged row with finite error at the
// tightest tolerance (the most accurately solved discrete problem: a looser tolerance can hide
// discretisation error behind algebraic error, either way); then minus the least-squares slope
// of log(error) against log(N) over those meshes whose error is above kErrorFloor. Status:
//   fitted            at least 2 meshes above the floor: `order` is that slope
//   exact             every mesh at or below the floor: the method is exact on the case (up to
//                     rounding), there is no slope to fit
//   too_few_points    fewer than 2 meshes above the floor, not all at it
//   no_converged_run  the method has rows on the case, none converged with a finite error
// Cheapest run of (case, level): the converged row with finite error <= level and the least
// wall_seconds (the median of the repetitions) over every method; on a tie, the first by index.
//
// summary.json (format_version kSummaryFormatVersion; numbers as doubles that read back
// exactly, null where a value does not exist; in the file, each object's keys are sorted):
//   {"format_version": 1,
//    "source": {"file": "runs.csv", "rows": ROWS},      rows summarised (a check of staleness)
//    "error_floor": 1e-12, "accuracy_levels": [1e-4, 1e-6, 1e-8, 1e-10],
//    "methods": [METHOD, ...],                           in order of first index
//    "cases": [{"case": CASE,                            in order of first index
//               "expected_order": 2 | 0 | null,          the registered case's own kinematics
//                                                        (0: exact; null: a scene or unknown)
//               "orders": [{"method": METHOD, "extrapolate": false, "extrapolate_levels": 0,
//                           "status": "fitted" | "exact" | "too_few_points" | "no_converged_run",
//                           "order": 2.0 | null,         null unless fitted
//                           "fit_points": 3, "n_min": 8 | null, "n_max": 32 | null,
//                           "max_error": 1.4e-3 | null,  over `points`
//                           "points": [{"elements": 8, "tolerance": 1e-9, "error": 1.4e-3,
//                                       "in_fit": true, "index": 1}, ...]}, ...],  by N
//               "cheapest": [{"level": 1e-4,
//                             "run": {"method": METHOD, "elements": 32, "tolerance": 1e-9,
//                                     "wall_seconds": 7.2e-4, "error": 9.0e-5, "index": 13}
//                                    | null}, ...]}, ...]}  one per accuracy level
//   A method appears in a case's "orders" when it has at least one row on the case.
#pragma once

#include <array>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"

namespace jb {

// The rounding floor of the error measures (each case's relative |dr|/L or the like). Errors at
// or below it are rounding, not discretisation: the solved state is as close to the exact one
// as double precision resolves (the extremes suite, docs/extremes.md, finds the measures'
// floors from 1e-14 to 2e-12, by section stiffness and N), so a smaller error says nothing more
// about the discretisation. Such points are left out of fitted orders, drawn at the floor in
// the figures, and no accuracy level is at or below it.
inline constexpr double kErrorFloor = 1e-12;

// The accuracy levels of every cheapest-method table (summary.txt, summary.json, paper/'s
// tables, `jointbench race`): every second decade from 1e-4, the accuracy of engineering
// practice and of the reference code's first points, to 1e-10, the tightest level still two
// decades above kErrorFloor, so that reaching it is discretisation accuracy and not rounding.
inline constexpr std::array<double, 4> kAccuracyLevels = {1e-4, 1e-6, 1e-8, 1e-10};
static_assert(kAccuracyLevels.back() > kErrorFloor, "an accuracy level at the rounding floor");

// The `format_version` of summary.json; raised when a reader would misread the file.
inline constexpr int kSummaryFormatVersion = 1;

struct ConvergencePoint {
  int elements = 0;
  double tolerance = 0, error = 0;
  bool in_fit = false;  // error above kErrorFloor
  int index = 0;        // the row's index in runs.csv
};

struct OrderEstimate {
  enum class Status { kFitted, kExact, kTooFewPoints, kNoConvergedRun };
  Status status = Status::kNoConvergedRun;
  double order = 0;                           // -d log(error) / d log(N) when kFitted, else 0
  int points = 0;                             // meshes in the fit
  int n_min = 0, n_max = 0;                   // of the fit (0: none)
  double max_error = -1;                      // over `mesh_points` (-1: none)
  std::vector<ConvergencePoint> mesh_points;  // per N, the row used, sorted by N
};
const char* ToString(OrderEstimate::Status status);

// Over the rows of one case and one method (the `solver` column).
OrderEstimate ObservedOrder(const std::vector<RunRow>& rows, const std::string& case_name,
                            const std::string& method);

// The cheapest run of case_name at `level` (null if none reaches it). Rows are taken in the
// order given; Summarize sorts them by index first.
const RunRow* CheapestRun(const std::vector<RunRow>& rows, const std::string& case_name,
                          double level);

struct MethodSummary {
  std::string method;
  bool extrapolate = false;  // its rows are Richardson rows (the `extrapolate` column)
  OrderEstimate order;
  int extrapolate_levels = 0;  // their levels (0, 2 or 3)
};
struct CheapestAtLevel {
  double level = 0;
  std::optional<RunRow> run;
};
struct CaseSummary {
  std::string case_name;
  std::optional<double> expected_order;   // AnalyticCase::ExpectedOrder; none for scenes
  std::vector<MethodSummary> methods;     // those with rows on the case, in order of methods
  std::vector<CheapestAtLevel> cheapest;  // one per kAccuracyLevels
};
struct Summary {
  int rows = 0;
  std::vector<std::string> methods;  // in order of first index
  std::vector<CaseSummary> cases;    // in order of first index
};

Summary Summarize(std::vector<RunRow> rows);
nlohmann::json SummaryJson(const Summary& summary);
std::string SummaryTable(const Summary& summary);  // summary.txt
inline std::string SummaryTable(const std::vector<RunRow>& rows) {
  return SummaryTable(Summarize(rows));
}

// DIR/summary.txt and DIR/summary.json of `rows`, each written atomically.
void WriteSummaryFiles(const std::string& dir, const std::vector<RunRow>& rows);

// `jointbench summary DIR`: both files from DIR/runs.csv, the table on `out`; returns the exit
// status (0 written, 2 DIR/runs.csv missing or unreadable, the message on `err`).
int RunSummary(const std::string& dir, std::ostream& out, std::ostream& err);

}  // namespace jb
