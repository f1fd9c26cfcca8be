// SPDX-License-Identifier: MIT
#include "bench/history/history_db.h"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "bench/harness/merge.h"
#include "bench/harness/run_record.h"

namespace jb {
namespace {

constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE runs(id INTEGER PRIMARY KEY, added TEXT NOT NULL, source TEXT NOT NULL,
                  suite TEXT, rows INTEGER, version TEXT, revision TEXT, dirty INTEGER,
                  build_type TEXT, compiler TEXT, flags TEXT, machine TEXT, date TEXT,
                  provenance TEXT);
CREATE TABLE results(run_id INTEGER NOT NULL REFERENCES runs(id), case_name TEXT NOT NULL,
                     method TEXT NOT NULL, elements INTEGER, tolerance REAL, status TEXT,
                     iterations INTEGER, error REAL, wall_seconds REAL, extrapolate INTEGER,
                     run_index INTEGER);
CREATE INDEX results_by_run ON results(run_id);
PRAGMA user_version = 1;
)sql";

// Version 1 -> 2: the spread of the repetitions and the jobs that shared the machine.
constexpr const char* kMigrateV1ToV2 = R"sql(
ALTER TABLE results ADD COLUMN wall_seconds_min REAL;
ALTER TABLE results ADD COLUMN wall_seconds_max REAL;
ALTER TABLE results ADD COLUMN repetitions INTEGER;
ALTER TABLE results ADD COLUMN jobs INTEGER;
PRAGMA user_version = 2;
)sql";

class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(path + ": " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), -1, SQLITE_TRANSIENT);
  }
  void Bind(int i, double v) {
    if (std::isnan(v))
      sqlite3_bind_null(stmt_, i);
    else
      sqlite3_bind_double(stmt_, i, v);
  }
  void Bind(int i, long v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, bool v) { sqlite3_bind_int64(stmt_, i, v ? 1 : 0); }
  // True while there is a row; throws on an error.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(path_ + ": " + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  bool IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(stmt_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double Real(int c) const {
    return IsNull(c) ? std::numeric_limits<double>::quiet_NaN() : sqlite3_column_double(stmt_, c);
  }
  long Int(int c, long if_null = 0) const {
    return IsNull(c) ? if_null : static_cast<long>(sqlite3_column_int64(stmt_, c));
  }

 private:
  std::string path_;
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const std::string& path, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw std::runtime_error(path + ": " + text);
  }
}

int UserVersion(sqlite3* db, const std::string& path) {
  Statement s(db, path, "PRAGMA user_version");
  return s.Step() ? static_cast<int>(s.Int(0)) : 0;
}

bool HasTables(sqlite3* db, const std::string& path) {
  Statement s(db, path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'");
  return s.Step() && s.Int(0) > 0;
}

std::string StringOr(const nlohmann::json& j, const char* key, const std::string& fallback) {
  if (j.is_object() && j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
  return fallback;
}

// run.json of `jointbench run` or `race` has "provenance" and "start_time"; a merged one has
// them in each of its "shards"; one written before provenance existed has only "git".
struct RunIdentity {
  nlohmann::json provenance;
  std::string date, suite;
};
RunIdentity IdentityOf(const nlohmann::json& record) {
  const nlohmann::json* r = &record;
  if (!record.contains("provenance") && record.contains("shards") && record["shards"].is_array() &&
      !record["shards"].empty())
    r = &record["shards"][0];
  RunIdentity id;
  if (r->contains("provenance") && (*r)["provenance"].is_object()) {
    id.provenance = (*r)["provenance"];
  } else {
    // Before provenance existed run.json had the same facts in "git", "compiler", "machine".
    const nlohmann::json git = r->value("git", nlohmann::json::object());
    const nlohmann::json compiler = r->value("compiler", nlohmann::json::object());
    const nlohmann::json machine = r->value("machine", nlohmann::json::object());
    const std::string host = StringOr(machine, "hostname", "");
    const std::string cpu = StringOr(machine, "cpu", "");
    id.provenance = {{"version", "unknown"},
                     {"revision", StringOr(git, "revision", "unknown")},
                     {"dirty", git.is_object() && git.value("dirty", false)},
                     {"build_type", StringOr(compiler, "build_type", "unknown")},
                     {"compiler", StringOr(compiler, "id", "unknown")},
                     {"flags", StringOr(compiler, "flags", "unknown")},
                     {"machine", host.empty() && cpu.empty() ? "unknown" : host + ", " + cpu},
                     {"date", StringOr(*r, "start_time", "unknown")}};
  }
  id.date = StringOr(*r, "start_time", StringOr(id.provenance, "date", "unknown"));
  id.suite = r->contains("suite") ? StringOr((*r)["suite"], "name", "") : "";
  return id;
}

}  // namespace

const char* HistorySchemaV1Sql() { return kSchemaV1; }

HistoryDb::HistoryDb(const std::string& path, Mode mode) : path_(path) {
  namespace fs = std::filesystem;
  const bool read_only = mode == Mode::kReadOnly;
  if (read_only && !fs::exists(path))
    throw std::runtime_error(path + ": no such history (store runs with `history add` first)");
  const fs::path parent = fs::path(path).parent_path();
  if (!read_only && !parent.empty()) fs::create_directories(parent);
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 10000);  // two CI jobs adding at once wait for each other
    Exec(db_, path_, "PRAGMA foreign_keys = ON");
    if (!read_only) Exec(db_, path_, "BEGIN IMMEDIATE");
    int version = UserVersion(db_, path_);
    if (version == 0 && HasTables(db_, path_))
      throw std::runtime_error(path + ": not a jointbench history (tables without a version)");
    if (version > kHistorySchemaVersion)
      throw std::runtime_error(path + ": history schema version " + std::to_string(version) +
                               ", newer than this binary's " +
                               std::to_string(kHistorySchemaVersion));
    if (read_only && version == 0)
      throw std::runtime_error(path + ": an empty file, not a jointbench history");
    if (!read_only) {
      if (version == 0) {
        Exec(db_, path_, kSchemaV1);
        version = 1;
      }
      if (version == 1) {
        Exec(db_, path_, kMigrateV1ToV2);
        version = 2;
      }
      Exec(db_, path_, "COMMIT");
    }
    version_ = version;
  } catch (...) {
    if (!read_only) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

HistoryDb::~HistoryDb() { sqlite3_close(db_); }

int HistoryDb::SchemaVersion() const { return UserVersion(db_, path_); }

std::vector<long> HistoryDb::AddResults(const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  struct Folder {
    std::string source;
    std::vector<RunRow> rows;
    RunIdentity id;
  };
  std::vector<Folder> folders;
  for (const std::string& dir : dirs) {  // every folder read first: a bad one stores nothing
    const std::string csv = (fs::path(dir) / "runs.csv").string();
    if (!fs::exists(csv)) throw std::runtime_error(csv + ": missing (not a results folder)");
    Folder f;
    f.source = fs::absolute(dir).lexically_normal().string();
    f.rows = ReadRunsCsv(csv);  // names the file and line of a bad row
    f.id = IdentityOf(ReadRunJson((fs::path(dir) / "run.json").string()));
    for (const Folder& other : folders)
      if (other.source == f.source)
        throw std::runtime_error(dir + ": given twice (stored once per `history add`)");
    folders.push_back(std::move(f));
  }
  Exec(db_, path_, "BEGIN IMMEDIATE");
  try {
    Statement seen(db_, path_, "SELECT id FROM runs WHERE source = ? AND date = ?");
    for (const Folder& f : folders) {
      seen.Bind(1, f.source);
      seen.Bind(2, f.id.date);
      if (seen.Step())
        throw std::runtime_error(f.source + ": already stored as run " +
                                 std::to_string(seen.Int(0)) + " (the same run date, " + f.id.date +
                                 ")");
      seen.Reset();
    }
    Statement run(db_, path_,
                  "INSERT INTO runs(added, source, suite, rows, version, revision, dirty, "
                  "build_type, compiler, flags, machine, date, provenance) "
                  "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Statement row(db_, path_,
                  "INSERT INTO results(run_id, case_name, method, elements, tolerance, status, "
                  "iterations, error, wall_seconds, extrapolate, run_index, wall_seconds_min, "
                  "wall_seconds_max, repetitions, jobs) "
                  "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    std::vector<long> ids;
    const std::string added = NowIso8601();
    for (const Folder& f : folders) {
      const nlohmann::json& p = f.id.provenance;
      run.Bind(1, added);
      run.Bind(2, f.source);
      run.Bind(3, f.id.suite);
      run.Bind(4, static_cast<long>(f.rows.size()));
      run.Bind(5, StringOr(p, "version", "unknown"));
      run.Bind(6, StringOr(p, "revision", "unknown"));
      run.Bind(7, p.value("dirty", false));
      run.Bind(8, StringOr(p, "build_type", "unknown"));
      run.Bind(9, StringOr(p, "compiler", "unknown"));
      run.Bind(10, StringOr(p, "flags", "unknown"));
      run.Bind(11, StringOr(p, "machine", "unknown"));
      run.Bind(12, f.id.date);
      run.Bind(13, p.dump());
      run.Step();
      run.Reset();
      const long run_id = static_cast<long>(sqlite3_last_insert_rowid(db_));
      for (const RunRow& r : f.rows) {
        row.Bind(1, run_id);
        row.Bind(2, r.case_name);
        row.Bind(3, r.solver);
        row.Bind(4, r.elements);
        row.Bind(5, r.tolerance);
        row.Bind(6, r.status);
        row.Bind(7, r.iterations);
        row.Bind(8, r.error);
        row.Bind(9, r.wall_seconds);
        row.Bind(10, r.extrapolate_levels);
        row.Bind(11, r.index);
        row.Bind(12, r.wall_seconds_min);
        row.Bind(13, r.wall_seconds_max);
        row.Bind(14, r.repetitions);
        row.Bind(15, r.jobs);
        row.Step();
        row.Reset();
      }
      ids.push_back(run_id);
    }
    Exec(db_, path_, "COMMIT");
    return ids;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<StoredRun> HistoryDb::Runs() const {
  std::vector<StoredRun> runs;
  Statement r(db_, path_,
              "SELECT id, added, source, suite, version, revision, dirty, date, provenance "
              "FROM runs ORDER BY id");
  while (r.Step()) {
    StoredRun s;
    s.id = r.Int(0);
    s.added = r.Text(1);
    s.source = r.Text(2);
    s.suite = r.Text(3);
    s.version = r.Text(4);
    s.revision = r.Text(5);
    s.dirty = r.Int(6) != 0;
    s.date = r.Text(7);
    s.provenance = nlohmann::json::parse(r.Text(8), nullptr, /*allow_exceptions=*/false);
    runs.push_back(std::move(s));
  }
  // A version-1 file (read-only, unmigrated) has no spread columns: NULL in their place.
  Statement q(db_, path_,
              version_ >= 2
                  ? "SELECT case_name, method, elements, tolerance, status, iterations, error, "
                    "wall_seconds, extrapolate, run_index, wall_seconds_min, wall_seconds_max, "
                    "repetitions, jobs FROM results WHERE run_id = ? ORDER BY rowid"
                  : "SELECT case_name, method, elements, tolerance, status, iterations, error, "
                    "wall_seconds, extrapolate, run_index, NULL, NULL, NULL, NULL FROM results "
                    "WHERE run_id = ? ORDER BY rowid");
  for (StoredRun& s : runs) {
    q.Bind(1, s.id);
    while (q.Step()) {
      RunRow row;
      row.case_name = q.Text(0);
      row.solver = q.Text(1);
      row.elements = static_cast<int>(q.Int(2));
      row.tolerance = q.Real(3);
      row.status = q.Text(4);
      row.iterations = static_cast<int>(q.Int(5));
      row.error = q.Real(6);
      row.wall_seconds = q.Real(7);
      const int levels = q.Int(8);  // 1: a two-level row stored before the levels were
      row.extrapolate_levels = levels == 1 ? 2 : levels;
      row.index = static_cast<int>(q.Int(9));
      // A version-1 row has no spread: its band is the median alone.
      row.wall_seconds_min = q.IsNull(10) ? row.wall_seconds : q.Real(10);
      row.wall_seconds_max = q.IsNull(11) ? row.wall_seconds : q.Real(11);
      row.repetitions = static_cast<int>(q.Int(12, 1));
      row.jobs = static_cast<int>(q.Int(13, 1));
      s.rows.push_back(std::move(row));
    }
    q.Reset();
  }
  return runs;
}

}  // namespace jb
