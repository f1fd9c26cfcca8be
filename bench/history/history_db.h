// SPDX-License-Identifier: MIT
// The performance history: results folders of `jointbench run` (and race, merge) stored in one
// SQLite file, so that the cheapest time to each accuracy level can be followed across
// revisions (`jointbench history add`, `history report`; docs/history.md).
//
// Schema (version kHistorySchemaVersion, in SQLite's `PRAGMA user_version`):
//   runs(id INTEGER PRIMARY KEY, added TEXT, source TEXT, suite TEXT, rows INTEGER,
//        version TEXT, revision TEXT, dirty INTEGER, build_type TEXT, compiler TEXT,
//        flags TEXT, machine TEXT, date TEXT, provenance TEXT)
//     one stored results folder: when it was added (UTC, ISO 8601), the folder as given, the
//     suite's name, how many rows, and the provenance of the binary that produced it (run.json's
//     "provenance", bench/harness/build_info.h; the whole object as JSON text in `provenance`).
//     `date` is the run's date: run.json's start_time, else the provenance date.
//   results(run_id INTEGER REFERENCES runs(id), case_name TEXT, method TEXT, elements INTEGER,
//           tolerance REAL, status TEXT, iterations INTEGER, error REAL, wall_seconds REAL,
//           wall_seconds_min REAL, wall_seconds_max REAL, repetitions INTEGER, jobs INTEGER,
//           extrapolate INTEGER, run_index INTEGER)
//     the summary rows of runs.csv (bench/harness/run_row.h): `method` is the solver column,
//     `extrapolate` the Richardson levels (0, 2 or 3; 1 in rows stored before there were three,
//     read as 2),
//     `wall_seconds` the median of the repetitions and [wall_seconds_min, wall_seconds_max]
//     their spread, the noise band of the history report. An error that is not a number is
//     stored as NULL and read back as NaN.
// Versions: 1, the first layout, stored the median alone (no wall_seconds_min,
// wall_seconds_max, repetitions, jobs); 2 adds them. Opening a version-1 file for writing migrates
// it in one transaction: the columns are added, NULL in the old rows (read back as min = max =
// median, repetitions = 1, jobs = 1: no noise band is known for them); read-only, it is read as it
// is, with the same values. A file of a newer version than this binary's is refused.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"

struct sqlite3;

namespace jb {

inline constexpr int kHistorySchemaVersion = 2;

// The default database of `history add` and `history report` when --db is not given.
inline constexpr const char* kDefaultHistoryDb = "results/history.sqlite";

struct StoredRun {
  long id = 0;
  std::string added, source, suite;
  nlohmann::json provenance;  // {"version", "revision", "dirty", ...}; fields may be "unknown"
  std::string version, revision, date;
  bool dirty = false;
  std::vector<RunRow> rows;  // case, solver (the method), elements, tolerance, status,
                             // iterations, error, wall_seconds(+min, max), repetitions, jobs,
                             // extrapolate, index
};

class HistoryDb {
 public:
  enum class Mode { kReadWrite, kReadOnly };
  // Opens the database at `path`. kReadWrite creates it (and its folder) when absent and
  // migrates an older schema; kReadOnly (`history report`) writes nothing, takes no write lock
  // and reads an older schema as it is. Throws std::runtime_error naming the file on an SQLite
  // error, a missing file (kReadOnly), a newer schema or a file that is not a jointbench
  // history.
  explicit HistoryDb(const std::string& path, Mode mode = Mode::kReadWrite);
  ~HistoryDb();
  HistoryDb(const HistoryDb&) = delete;
  HistoryDb& operator=(const HistoryDb&) = delete;

  // The version of the file's schema after opening (kHistorySchemaVersion).
  int SchemaVersion() const;

  // Stores each results folder (DIR/runs.csv and DIR/run.json) as one run, all of them in one
  // transaction; returns their ids. Every folder is read before anything is stored. Throws
  // (std::runtime_error, or InputError for run.json) naming the file, and the line, of a
  // missing or malformed runs.csv or run.json, and for a folder already stored (the same
  // folder with the same run date: an accidental second `add`); nothing is stored then.
  std::vector<long> AddResults(const std::vector<std::string>& dirs);
  long AddResults(const std::string& dir) { return AddResults(std::vector<std::string>{dir})[0]; }

  // Every stored run with its rows, in the order they were added.
  std::vector<StoredRun> Runs() const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  int version_ = 0;  // the file's schema version
};

// The version-1 tables and user_version, as SQL (the migration test writes a version-1 file).
const char* HistorySchemaV1Sql();

}  // namespace jb
