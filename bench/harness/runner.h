// SPDX-License-Identifier: MIT
// `jointbench run`: executes an expanded suite (bench/harness/suite.h), one row per run in
// DIR/runs.csv, flushed as each run ends; DIR/run.json records machine, compiler, library
// versions, git revision, times and the resolved suite (bench/harness/run_record.h); at the
// end (also when interrupted), DIR/summary.txt and DIR/summary.json summarise every row of
// runs.csv (bench/harness/summary.h).
//
// Timing: with repetitions R > 1 (and warmup), one untimed run, then R timed runs; the row
// holds the median wall time and the min/max spread; accuracy columns come from the first
// timed run (runs are deterministic, so every repetition gives the same).
// Long runs: progress with count, current run and ETA on a terminal, one line per finished
// case otherwise; --resume skips rows already in DIR/runs.csv; Ctrl-C stops taking new runs,
// lets running ones finish their row (a second Ctrl-C exits at once) and leaves a valid CSV;
// --jobs K runs K runs at a time (the `jobs` column says so); --shard i/n takes the runs whose
// index is i modulo n.
#pragma once

#include <string>
#include <vector>

#include "bench/harness/run_row.h"
#include "bench/harness/suite.h"

namespace jb {

struct RunnerOptions {
  std::string out_dir = "results/run";
  bool resume = false;
  int jobs = 1;
  int shard_index = 0, shard_count = 1;
  std::string command_line;  // recorded in run.json
  // Also the final shape of every run (its first timed repetition) as
  // DIR/vtk/<index>-<case>-<solver>-N<elements>-tol<tolerance>.vtp (bench/harness/vtk_output.h).
  bool vtk = false;
};

struct RunnerResult {
  std::vector<RunRow> rows;  // every row of DIR/runs.csv at the end, sorted by index
  int executed = 0, skipped = 0;
  bool interrupted = false;
};

RunnerResult RunSuite(const Suite& suite, const RunnerOptions& options);

// One run of the suite (with its repetitions); `jobs` is recorded in the row. With a
// vtk_path, the first repetition's final shape is written there.
RunRow ExecuteRun(const Suite& suite, const RunSpec& spec, int jobs,
                  const std::string& vtk_path = "");
// The file name of a run's shape under DIR/vtk/ (the case's base name for a scene file).
std::string VtkFileName(const RunSpec& spec, const std::string& solver_label);

}  // namespace jb
