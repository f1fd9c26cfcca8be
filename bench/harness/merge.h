// SPDX-License-Identifier: MIT
// `jointbench merge OUT SHARD_DIR...`: joins the results folders of the shards of one suite
// (`jointbench run SUITE --shard i/n --out DIR`) into one results folder.
//
// Contract.
//   OUT/runs.csv  the union of the shards' rows, sorted by `index` (RunRow). Rows with the same
//                 Key() are one run computed twice: their accuracy columns (status, iterations,
//                 error, residual, energy, evaluation counts; reproducible by RunRow's
//                 contract) must be identical, and the row is kept once (the lowest index).
//                 Two different runs with the same `index` mean the shards come from different
//                 suites. Both are bad input.
//   OUT/run.json  {"format_version": 1, "merged_from": [SHARD_DIR as given],
//                 "shards": [each shard's run.json]} (run_record.h).
//   OUT/summary.txt, OUT/summary.json  the summary of the merged rows (summary.h); the
//                 shards' own summaries are of their slices only.
// Every shard folder must hold runs.csv and run.json. OUT is created when absent; an OUT that
// exists and is not empty is refused unless `force`. All inputs are read and checked before
// anything is written, and each file is written atomically (temporary file, then rename), so
// bad input leaves OUT untouched.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"

namespace jb {

// The rows of one runs.csv and the line each came from (for messages).
struct ShardRows {
  std::string file;
  std::vector<RunRow> rows;
  std::vector<int> lines;  // lines[k] is the line of rows[k] in `file`
};

struct MergeOptions {
  bool force = false;  // overwrite OUT/runs.csv and OUT/run.json in a non-empty OUT
};

struct MergeSummary {
  int shards = 0;
  int rows = 0;                 // rows written
  int duplicates = 0;           // identical rows kept once
  std::vector<int> index_gaps;  // indices in [0, max index] that no shard holds
};

// Reads `path` with ReadRunsCsv and finds each row's line. Throws like ReadRunsCsv.
ShardRows ReadShardRows(const std::string& path);

// The union sorted by index (pure). Throws InputError naming the file, line and column of a
// conflicting duplicate or an index held by two different runs.
std::vector<RunRow> MergeRows(const std::vector<ShardRows>& shards, int* duplicates);

// Reads a shard's run.json (a JSON object). Throws InputError(FILE, LINE, ...) when it is
// missing or malformed.
nlohmann::json ReadRunJson(const std::string& path);

// Writes `text` to `path` through `path.tmp` and a rename. Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& text);

// The whole merge. Throws InputError (or ReadRunsCsv's std::runtime_error) on bad input.
MergeSummary MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                         const MergeOptions& options);

// The command: a one-line report on `out`, warnings and errors on `err`; returns the exit
// status (0 merged, 2 bad input).
int RunMerge(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
             const MergeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace jb
