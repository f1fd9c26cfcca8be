// SPDX-License-Identifier: MIT
#include "bench/harness/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "models/scene/scene_error.h"

namespace jb {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The first row of each Key, in file order; counts the repeats.
std::vector<const RunRow*> Unique(const std::vector<RunRow>& rows, int* duplicates) {
  std::map<std::string, bool> seen;
  std::vector<const RunRow*> out;
  for (const RunRow& r : rows) {
    if (!seen.emplace(r.Key(), true).second) {
      ++*duplicates;
      continue;
    }
    out.push_back(&r);
  }
  return out;
}

RowComparison CompareRow(const RunRow& base, const RunRow& now, const CompareOptions& o) {
  RowComparison rc;
  rc.base = base;
  rc.now = now;
  rc.error_floor = ErrorFloor(base.tolerance);
  rc.error_grew = ErrorGrew(base.error, now.error, o.error_threshold, rc.error_floor);
  rc.lost_convergence = base.Converged() && !now.Converged();
  const bool timed = std::isfinite(base.wall_seconds) && std::isfinite(now.wall_seconds) &&
                     base.wall_seconds > 0 && now.wall_seconds > 0;
  rc.time_ratio =
      timed ? now.wall_seconds / base.wall_seconds : std::numeric_limits<double>::quiet_NaN();
  rc.trend = TrendOf(rc.time_ratio, o.time_noise);
  return rc;
}

void Tally(const RowComparison& rc, Comparison* c, double* log_sum) {
  c->error_regressions += rc.error_grew;
  c->convergence_losses += rc.lost_convergence;
  c->regressed_rows += rc.Regressed();
  c->slower += rc.trend == TimeTrend::kSlower;
  c->faster += rc.trend == TimeTrend::kFaster;
  c->jobs_differ += rc.base.jobs != rc.now.jobs;
  if (rc.trend != TimeTrend::kUnknown) {
    ++c->timed;
    *log_sum += std::log(rc.time_ratio);
  }
}

// "case solver N=16 tol=1e-10", the readable form of a Key.
std::string Label(const RunRow& r) {
  return r.case_name + " " + r.solver + " N=" + std::to_string(r.elements) +
         " tol=" + Fmt("%.3g", r.tolerance);
}

std::string RegressionLine(const RowComparison& rc, const CompareOptions& o) {
  std::string line = "REGRESSED " + Label(rc.base) + ":";
  if (rc.lost_convergence) line += " status " + rc.base.status + " -> " + rc.now.status + ";";
  if (rc.error_grew) {
    line += " error " + Fmt("%.3e", rc.base.error) + " -> " + Fmt("%.3e", rc.now.error);
    if (rc.base.error >= rc.error_floor && std::isfinite(rc.now.error))
      line += " (x" + Fmt("%.3g", rc.now.error / rc.base.error) + " > x" +
              Fmt("%.3g", 1 + o.error_threshold) + ")";
    else if (std::isfinite(rc.now.error))
      line += " (above x" + Fmt("%.3g", 1 + o.error_threshold) + " the error floor " +
              Fmt("%.0e", rc.error_floor) + ")";
    line += ";";
  }
  line.pop_back();
  return line;
}

const char* TrendName(TimeTrend t) {
  switch (t) {
    case TimeTrend::kSlower:
      return "slower";
    case TimeTrend::kFaster:
      return "faster";
    case TimeTrend::kNoise:
      return "";
    case TimeTrend::kUnknown:
      return "no time";
  }
  return "";
}

// Left-aligned columns, two spaces apart.
void PrintTable(const std::vector<std::vector<std::string>>& rows, std::ostream& out) {
  std::vector<size_t> width;
  for (const auto& r : rows) {
    width.resize(std::max(width.size(), r.size()), 0);
    for (size_t k = 0; k < r.size(); ++k) width[k] = std::max(width[k], r[k].size());
  }
  for (const auto& r : rows) {
    std::string line;
    for (size_t k = 0; k < r.size(); ++k)
      line += r[k] + (k + 1 < r.size() ? std::string(width[k] - r[k].size() + 2, ' ') : "");
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << "\n";
  }
}

void PrintRowTable(const Comparison& c, std::ostream& out) {
  std::vector<std::vector<std::string>> t = {{"case", "solver", "elements", "tolerance", "status",
                                              "error base", "error new", "time base", "time new",
                                              "ratio", "note"}};
  for (const RowComparison& rc : c.matched) {
    std::string status = rc.base.status;
    if (rc.now.status != rc.base.status) status += "->" + rc.now.status;
    std::string note = TrendName(rc.trend);
    if (rc.Regressed()) note = note.empty() ? "REGRESSED" : "REGRESSED, " + note;
    if (rc.base.jobs != rc.now.jobs)
      note += std::string(note.empty() ? "" : ", ") + "jobs " + std::to_string(rc.base.jobs) +
              "->" + std::to_string(rc.now.jobs);
    t.push_back({rc.base.case_name, rc.base.solver, std::to_string(rc.base.elements),
                 Fmt("%.3g", rc.base.tolerance), status, Fmt("%.3e", rc.base.error),
                 Fmt("%.3e", rc.now.error), Fmt("%.3g", rc.base.wall_seconds),
                 Fmt("%.3g", rc.now.wall_seconds),
                 rc.trend == TimeTrend::kUnknown ? "-" : Fmt("%.3f", rc.time_ratio), note});
  }
  out << "\n";
  PrintTable(t, out);
}

void PrintSummary(const Comparison& c, const CompareOptions& o, std::ostream& out) {
  out << "\nsummary: " << c.matched.size() << " matched, " << c.regressed_rows << " regressed ("
      << c.error_regressions << " error growth > " << Fmt("%g", 100 * o.error_threshold) << " %, "
      << c.convergence_losses << " lost convergence), " << c.missing.size() << " missing in NEW, "
      << c.added.size() << " new in NEW";
  if (c.duplicates_ignored > 0) out << ", " << c.duplicates_ignored << " duplicate rows ignored";
  out << "\ntime: geometric mean ratio NEW/BASE ";
  if (c.timed > 0)
    out << Fmt("%.3f", c.geometric_mean_time_ratio) << " over " << c.timed << " rows";
  else
    out << "n/a (no row with both times)";
  out << "; " << c.slower << " slower, " << c.faster << " faster beyond the noise +-"
      << Fmt("%g", 100 * o.time_noise) << " % (times never fail)\n";
  if (c.jobs_differ > 0)
    out << "note: " << c.jobs_differ
        << " rows were timed with a different --jobs in BASE and NEW; their ratios compare "
           "different machine loads\n";
  out << "result: " << (c.Failed() ? "FAIL" : "OK") << "\n";
}

// Throws InputError(file, 0, flag, ...) for an invalid option.
void CheckOptions(const CompareOptions& o, const std::string& file) {
  if (!std::isfinite(o.error_threshold) || o.error_threshold < 0)
    throw InputError(file, 0, "--error-threshold",
                     "must be a finite number >= 0 (a relative growth, 0.1 = 10 %)");
  if (!std::isfinite(o.time_noise) || o.time_noise < 0)
    throw InputError(file, 0, "--time-noise",
                     "must be a finite number >= 0 (a relative change, 0.25 = 25 %)");
}

}  // namespace

bool CompareOptions::IsValid(std::string* error) const {
  try {
    CheckOptions(*this, "compare");
    return true;
  } catch (const InputError& e) {
    *error = e.what();
    return false;
  }
}

double ErrorFloor(double tolerance) {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return kRoundingErrorFloor;
  return std::max(kToleranceFloorFactor * tolerance, kRoundingErrorFloor);
}

bool ErrorGrew(double error_base, double error_now, double threshold, double floor) {
  if (std::isnan(error_now)) return !std::isnan(error_base);
  if (std::isnan(error_base)) return false;  // NaN -> number is an improvement
  return error_now > std::max(error_base, floor) * (1 + threshold);
}

TimeTrend TrendOf(double ratio, double noise) {
  if (!std::isfinite(ratio) || ratio <= 0) return TimeTrend::kUnknown;
  if (ratio > 1 + noise) return TimeTrend::kSlower;
  if (ratio < 1 / (1 + noise)) return TimeTrend::kFaster;
  return TimeTrend::kNoise;
}

Comparison CompareRuns(const std::vector<RunRow>& base, const std::vector<RunRow>& now,
                       const CompareOptions& options) {
  Comparison c;
  const std::vector<const RunRow*> base_rows = Unique(base, &c.duplicates_ignored);
  const std::vector<const RunRow*> now_rows = Unique(now, &c.duplicates_ignored);
  std::map<std::string, const RunRow*> now_by_key, base_by_key;
  for (const RunRow* r : now_rows) now_by_key[r->Key()] = r;
  for (const RunRow* r : base_rows) base_by_key[r->Key()] = r;
  double log_sum = 0;
  for (const RunRow* b : base_rows) {
    const auto it = now_by_key.find(b->Key());
    if (it == now_by_key.end()) {
      c.missing.push_back(*b);
      continue;
    }
    c.matched.push_back(CompareRow(*b, *it->second, options));
    Tally(c.matched.back(), &c, &log_sum);
  }
  for (const RunRow* n : now_rows)
    if (!base_by_key.count(n->Key())) c.added.push_back(*n);
  c.geometric_mean_time_ratio =
      c.timed > 0 ? std::exp(log_sum / c.timed) : std::numeric_limits<double>::quiet_NaN();
  return c;
}

std::string ResolveRunsCsv(const std::string& path, const std::string& role) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const std::string csv = (fs::path(path) / "runs.csv").string();
    if (!fs::is_regular_file(csv, ec))
      throw InputError(path, 0, role, "results folder without runs.csv");
    return csv;
  }
  if (fs::is_regular_file(path, ec)) return path;
  throw InputError(path, 0, role, "no such results folder or runs.csv file");
}

void PrintComparison(const Comparison& c, const CompareOptions& options, std::ostream& out) {
  for (const RowComparison& rc : c.matched)
    if (rc.Regressed()) out << RegressionLine(rc, options) << "\n";
  for (const RunRow& r : c.missing)
    out << "MISSING   " << Label(r) << ": in BASE (index " << r.index << "), not in NEW\n";
  for (const RunRow& r : c.added)
    out << "ADDED     " << Label(r) << ": only in NEW (index " << r.index << "), not compared\n";
  if (!options.brief && !c.matched.empty()) PrintRowTable(c, out);
  PrintSummary(c, options, out);
}

int RunCompare(const std::string& base, const std::string& now, const CompareOptions& options,
               std::ostream& out, std::ostream& err) {
  try {
    CheckOptions(options, base);
    const std::vector<RunRow> base_rows = ReadRunsCsv(ResolveRunsCsv(base, "BASE"));
    const std::vector<RunRow> now_rows = ReadRunsCsv(ResolveRunsCsv(now, "NEW"));
    const Comparison c = CompareRuns(base_rows, now_rows, options);
    PrintComparison(c, options, out);
    return c.Failed() ? 1 : 0;
  } catch (const std::runtime_error& e) {  // InputError, or ReadRunsCsv's FILE:LINE errors
    err << e.what() << "\n";
    return 2;
  }
}

}  // namespace jb
