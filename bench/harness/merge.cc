// SPDX-License-Identifier: MIT
#include "bench/harness/merge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "bench/harness/run_record.h"
#include "bench/harness/summary.h"
#include "models/scene/scene_error.h"

namespace fs = std::filesystem;

namespace jb {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool SameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// The first accuracy column in which `a` and `b` differ, or "" when they agree; `values` gets
// "A vs B" for the message.
std::string AccuracyDifference(const RunRow& a, const RunRow& b, std::string* values) {
  const auto differ = [&](const char* column, const std::string& va, const std::string& vb) {
    *values = va + " vs " + vb;
    return std::string(column);
  };
  if (a.status != b.status) return differ("status", a.status, b.status);
  if (a.iterations != b.iterations)
    return differ("iterations", std::to_string(a.iterations), std::to_string(b.iterations));
  if (!SameNumber(a.error, b.error)) return differ("error", Num(a.error), Num(b.error));
  if (!SameNumber(a.residual, b.residual))
    return differ("residual", Num(a.residual), Num(b.residual));
  if (!SameNumber(a.energy, b.energy)) return differ("energy", Num(a.energy), Num(b.energy));
  if (a.energy_evaluations != b.energy_evaluations)
    return differ("energy_evaluations", std::to_string(a.energy_evaluations),
                  std::to_string(b.energy_evaluations));
  if (a.gradient_evaluations != b.gradient_evaluations)
    return differ("gradient_evaluations", std::to_string(a.gradient_evaluations),
                  std::to_string(b.gradient_evaluations));
  if (a.jacobian_evaluations != b.jacobian_evaluations)
    return differ("jacobian_evaluations", std::to_string(a.jacobian_evaluations),
                  std::to_string(b.jacobian_evaluations));
  return "";
}

struct Entry {
  const RunRow* row;
  const std::string* file;
  int line;
  std::string Where() const { return *file + ":" + std::to_string(line); }
};

std::vector<Entry> SortedEntries(const std::vector<ShardRows>& shards) {
  std::vector<Entry> entries;
  for (const ShardRows& s : shards)
    for (size_t k = 0; k < s.rows.size(); ++k)
      entries.push_back({&s.rows[k], &s.file, k < s.lines.size() ? s.lines[k] : 0});
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.row->index < b.row->index; });
  return entries;
}

// The line of `byte` (0-based offset) in `text`, counting from 1.
int LineOfByte(const std::string& text, size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
}

std::vector<int> IndexGaps(const std::vector<RunRow>& rows) {
  std::vector<int> gaps;
  int next = 0;
  for (const RunRow& r : rows) {
    for (; next < r.index; ++next) gaps.push_back(next);
    next = std::max(next, r.index + 1);
  }
  return gaps;
}

// Refuses an OUT that is a file, is one of the shards, or is not empty (unless force).
void CheckOut(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
              const MergeOptions& options) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;
  if (!fs::is_directory(out_dir, ec))
    throw InputError(out_dir, 0, "OUT", "exists and is not a folder");
  for (const std::string& s : shard_dirs)
    if (fs::equivalent(out_dir, s, ec))
      throw InputError(out_dir, 0, "OUT", "is also a shard folder; merge into a new folder");
  if (!options.force && !fs::is_empty(out_dir, ec))
    throw InputError(out_dir, 0, "OUT",
                     "exists and is not empty; pass --force to replace its runs.csv and run.json");
}

std::string RunsCsvText(const std::vector<RunRow>& rows) {
  std::string text = RunCsvHeader() + "\n";
  for (const RunRow& r : rows) text += ToCsvLine(r) + "\n";
  return text;
}

}  // namespace

ShardRows ReadShardRows(const std::string& path) {
  ShardRows s;
  s.file = path;
  s.rows = ReadRunsCsv(path);
  // ReadRunsCsv keeps every non-empty line after the header, in order, but a cut last line.
  std::ifstream in(path);
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno)
    if (lineno > 1 && !line.empty()) s.lines.push_back(lineno);
  s.lines.resize(s.rows.size());
  return s;
}

std::vector<RunRow> MergeRows(const std::vector<ShardRows>& shards, int* duplicates) {
  std::map<std::string, Entry> by_key;
  std::map<int, Entry> by_index;
  std::vector<RunRow> merged;
  for (const Entry& e : SortedEntries(shards)) {
    const std::string key = e.row->Key();
    const auto k = by_key.find(key);
    if (k != by_key.end()) {
      std::string values;
      const std::string column = AccuracyDifference(*k->second.row, *e.row, &values);
      if (!column.empty())
        throw InputError(*e.file, e.line, column,
                         "run '" + key + "' was also computed in " + k->second.Where() +
                             " with a different result (" + values +
                             "); accuracy columns are reproducible, so the shards disagree");
      ++*duplicates;
      continue;
    }
    const auto i = by_index.find(e.row->index);
    if (i != by_index.end())
      throw InputError(*e.file, e.line, "index",
                       "index " + std::to_string(e.row->index) + " is run '" + key +
                           "' here but '" + i->second.row->Key() + "' in " + i->second.Where() +
                           "; the shards come from different suites");
    by_key.emplace(key, e);
    by_index.emplace(e.row->index, e);
    merged.push_back(*e.row);
  }
  return merged;
}

nlohmann::json ReadRunJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "run.json", "missing or unreadable in the shard folder");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, LineOfByte(text, e.byte == 0 ? 0 : e.byte - 1), "run.json",
                     std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw InputError(path, 1, "run.json", "expected a JSON object");
  return j;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ":0: cannot be written");
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(tmp + ":0: error while writing");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ":0: cannot move '" + tmp + "' into place");
  }
}

MergeSummary MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                         const MergeOptions& options) {
  if (shard_dirs.empty()) throw InputError(out_dir, 0, "SHARD_DIR", "give at least one shard");
  CheckOut(out_dir, shard_dirs, options);
  std::vector<ShardRows> shards;
  nlohmann::json record = {{"format_version", kRunRecordFormatVersion},
                           {"merged_from", shard_dirs},
                           {"shards", nlohmann::json::array()}};
  for (const std::string& dir : shard_dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "SHARD_DIR", "no such folder");
    const std::string csv = (fs::path(dir) / "runs.csv").string();
    if (!fs::is_regular_file(csv, ec))
      throw InputError(dir, 0, "SHARD_DIR", "shard folder without runs.csv");
    shards.push_back(ReadShardRows(csv));
    record["shards"].push_back(ReadRunJson((fs::path(dir) / "run.json").string()));
  }
  MergeSummary summary;
  summary.shards = static_cast<int>(shards.size());
  const std::vector<RunRow> rows = MergeRows(shards, &summary.duplicates);
  summary.rows = static_cast<int>(rows.size());
  summary.index_gaps = IndexGaps(rows);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, 0, "OUT", "cannot be created (" + ec.message() + ")");
  WriteFileAtomically((fs::path(out_dir) / "runs.csv").string(), RunsCsvText(rows));
  WriteFileAtomically((fs::path(out_dir) / "run.json").string(), record.dump(2) + "\n");
  WriteSummaryFiles(out_dir, rows);
  return summary;
}

int RunMerge(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
             const MergeOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const MergeSummary s = MergeShards(out_dir, shard_dirs, options);
    out << "merged " << s.shards << " shards: " << s.rows << " rows";
    if (s.duplicates > 0) out << " (" << s.duplicates << " identical duplicates kept once)";
    out << " into " << (fs::path(out_dir) / "runs.csv").string() << "\n";
    if (!s.index_gaps.empty()) {
      err << "warning: " << s.index_gaps.size() << " indices below the largest are in no shard"
          << " (first: " << s.index_gaps.front()
          << "); a shard is incomplete or missing (`jointbench compare` will list the rows)\n";
    }
    return 0;
  } catch (const std::runtime_error& e) {
    err << e.what() << "\n";
    return 2;
  }
}

}  // namespace jb
