// SPDX-License-Identifier: MIT
// `jointbench compare BASE NEW`: the accuracy and status regressions of a results folder
// against a baseline, and its time ratios.
//
// Contract. Rows are matched by RunRow::Key() (case, solver, elements, tolerance). A matched
// row REGRESSES when
//   - its error grew beyond the relative threshold R above the row's error floor F:
//       error_new > (1 + R) max(error_base, F),
//     or NEW's error is NaN where BASE's was a number; or
//   - it converged in BASE and does not converge in NEW.
// The error floor of a row with solver tolerance t is
//       F = max(10 t, 1e-14)          (ErrorFloor)
// Errors at or below F count as equal: a solver stops anywhere its convergence measure is below
// t, so the error of a converged run moves by about t with the machine, the compiler and the
// solver (up to 1.3 t between the solvers of the quick suite at one case, mesh and tolerance);
// 10 t covers that. 1e-14 (about 45 ulps of 1) is the rounding floor of the relative errors at
// any tolerance. So 3e-15 -> 7e-15 at t = 1e-10 is equal, while 1e-12 -> 2e-9 at t = 1e-10 and
// 1e-4 -> 1.2e-4 (above any floor) regress.
// A row of BASE absent from NEW is MISSING, which fails like a regression; a row only in NEW is
// ADDED, reported and never a failure. Times never fail: the ratio NEW wall_seconds / BASE
// wall_seconds (both medians, RunRow) is reported per row with its geometric mean, and a ratio
// outside [1/(1+T), 1+T] is marked "slower" or "faster" beyond the noise T.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"

namespace jb {

struct CompareOptions {
  double error_threshold = 0.1;  // R: relative error growth tolerated (0.1 = 10 %)
  double time_noise = 0.25;      // T: time ratios within [1/(1+T), 1+T] are noise
  bool brief = false;            // print regressions and the summary only, no per-row table
  // False with a message for negative or non-finite values.
  bool IsValid(std::string* error) const;
};

enum class TimeTrend { kNoise, kSlower, kFaster, kUnknown };  // kUnknown: a time is <= 0 or NaN

struct RowComparison {
  RunRow base, now;
  double error_floor = 0;  // ErrorFloor(base.tolerance)
  bool error_grew = false;
  bool lost_convergence = false;
  double time_ratio = 0;  // now.wall_seconds / base.wall_seconds; NaN when kUnknown
  TimeTrend trend = TimeTrend::kUnknown;
  bool Regressed() const { return error_grew || lost_convergence; }
};

struct Comparison {
  std::vector<RowComparison> matched;  // in BASE order
  std::vector<RunRow> missing;         // in BASE, not in NEW (a failure)
  std::vector<RunRow> added;           // in NEW, not in BASE (reported only)
  int duplicates_ignored = 0;          // rows whose Key repeats an earlier row of the same file
  int error_regressions = 0, convergence_losses = 0, regressed_rows = 0;
  int slower = 0, faster = 0;            // time ratios beyond the noise
  int timed = 0;                         // rows with a defined time ratio
  int jobs_differ = 0;                   // matched rows timed with different --jobs
  double geometric_mean_time_ratio = 0;  // over the `timed` rows; NaN when timed == 0
  bool Failed() const { return regressed_rows > 0 || !missing.empty(); }
};

// The relative rounding floor of errors, and the floor's multiple of the solver tolerance.
constexpr double kRoundingErrorFloor = 1e-14;
constexpr double kToleranceFloorFactor = 10;
// F = max(10 tolerance, 1e-14); 1e-14 alone for a tolerance that is not a positive number.
double ErrorFloor(double tolerance);
// True when `error_now` grew beyond `threshold` relative to max(error_base, floor) (see the
// contract).
bool ErrorGrew(double error_base, double error_now, double threshold, double floor);
// The trend of a time ratio given the noise T.
TimeTrend TrendOf(double ratio, double noise);

// Compares two lists of rows (pure; options assumed valid).
Comparison CompareRuns(const std::vector<RunRow>& base, const std::vector<RunRow>& now,
                       const CompareOptions& options);

// The runs.csv of a results folder, or `path` itself when it is a file. Throws InputError
// (`PATH:0: key 'ROLE': ...`) when neither exists; `role` names the argument (BASE, NEW).
std::string ResolveRunsCsv(const std::string& path, const std::string& role);

// Regression lines, the per-row table (unless options.brief) and the summary.
void PrintComparison(const Comparison& c, const CompareOptions& options, std::ostream& out);

// The whole command: reads both files, prints to `out`, and returns the exit status
// (0 no regression, 1 regression or missing row, 2 bad input with FILE:LINE on `err`).
int RunCompare(const std::string& base, const std::string& now, const CompareOptions& options,
               std::ostream& out, std::ostream& err);

}  // namespace jb
