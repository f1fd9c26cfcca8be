// SPDX-License-Identifier: MIT
// One row of DIR/runs.csv: one run of (case, solver, elements, tolerance).
// The contract's columns come first; the rest are added (never renamed):
//   case, solver, elements, tolerance, status, iterations, wall_seconds, error, residual,
//   energy, cpu_seconds, wall_seconds_min, wall_seconds_max, repetitions, energy_evaluations,
//   gradient_evaluations, jacobian_evaluations, jobs, index, extrapolate, negative_eigenvalues,
//   zero_eigenvalues, extrapolate_levels
// `wall_seconds` is the median over the timed repetitions (after a warm-up when there are
// several), min/max their spread; `jobs` is how many runs shared the machine (--jobs), so the
// time columns say when they were measured in parallel; `index` is the run's position in the
// expanded suite (deterministic; shards and resume key on it). Accuracy columns (status,
// iterations, error, residual, energy, evaluations) come from the first timed repetition and
// are reproducible: a rerun gives the same values.
#pragma once

#include <string>
#include <vector>

namespace jb {

struct RunRow {
  std::string case_name, solver;
  int elements = 0;
  double tolerance = 0;
  std::string status;
  int iterations = 0;
  double wall_seconds = 0;
  double error = 0, residual = 0, energy = 0;
  double cpu_seconds = 0, wall_seconds_min = 0, wall_seconds_max = 0;
  int repetitions = 1;
  long energy_evaluations = 0, gradient_evaluations = 0, jacobian_evaluations = 0;
  int jobs = 1;
  int index = 0;
  // A Richardson row's levels: 0 none, 2 (N and 2N), 3 (N, 2N, 4N); `elements` is N. The
  // `extrapolate` column is 1 for any of them, `extrapolate_levels` the count.
  int extrapolate_levels = 0;
  // The inertia of the reduced tangent at the final state (Report::negative_eigenvalues): 0 on
  // a stable equilibrium; -1 when not known (files written before the column).
  int negative_eigenvalues = -1;
  // Rounding-zero eigenvalues there (Report::zero_eigenvalues: neutral modes); -1 when not known.
  int zero_eigenvalues = -1;

  // The identity of a run: case, solver, elements, tolerance.
  std::string Key() const;
  bool Converged() const { return status == "converged"; }
};

std::string RunCsvHeader();
std::string ToCsvLine(const RunRow& row);  // without the newline; numbers with 17 digits
// Reads DIR/runs.csv (or any such file). Throws std::runtime_error naming file and line on a
// malformed line; a truncated last line (an interrupted write) is skipped.
std::vector<RunRow> ReadRunsCsv(const std::string& path);

}  // namespace jb
