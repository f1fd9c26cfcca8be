// SPDX-License-Identifier: MIT
// The summary of a results folder (issue 5 item 4): for each case and accuracy level, the
// fastest solver that reached it and its time; and the observed order of convergence of each
// solver on each case (least-squares slope of log error against log N over the meshes, each
// at its tightest converged tolerance, errors above 1e-12 so that rounding floors do not count).
#pragma once

#include <string>
#include <vector>

#include "bench/harness/run_row.h"

namespace jb {

struct OrderEstimate {
  double order = 0;   // -d log(error) / d log(N)
  int points = 0;
  int n_min = 0, n_max = 0;
  bool exact = false;  // every error below 1e-12
  double max_error = -1;  // over the meshes used (-1: none)
};

// Over the converged rows of one case and one solver.
OrderEstimate ObservedOrder(const std::vector<RunRow>& rows, const std::string& case_name,
                            const std::string& solver);

// The converged run of case_name with error <= level and the least wall time (null if none):
// the "cheapest method per accuracy level" of the summary and of the race (race.h).
const RunRow* CheapestRun(const std::vector<RunRow>& rows, const std::string& case_name,
                          double level);

std::string SummaryTable(const std::vector<RunRow>& rows);

}  // namespace jb
