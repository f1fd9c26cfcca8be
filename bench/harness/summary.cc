// SPDX-License-Identifier: MIT
#include "bench/harness/summary.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <set>

#include "bench/cases/analytic_case.h"

namespace jb {
namespace {

constexpr double kErrorFloor = 1e-12;
const double kLevels[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8};

std::vector<std::string> Ordered(const std::vector<RunRow>& rows, bool cases) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const RunRow& r : rows) {
    const std::string& k = cases ? r.case_name : r.solver;
    if (seen.insert(k).second) out.push_back(k);
  }
  return out;
}

std::string Line(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Line(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", v);
  return buf;
}

}  // namespace

OrderEstimate ObservedOrder(const std::vector<RunRow>& rows, const std::string& case_name,
                            const std::string& solver) {
  std::map<int, const RunRow*> best;  // per N: the tightest converged tolerance
  for (const RunRow& r : rows) {
    if (r.case_name != case_name || r.solver != solver || !r.Converged() || !std::isfinite(r.error))
      continue;
    auto& b = best[r.elements];
    if (!b || r.tolerance < b->tolerance) b = &r;
  }
  OrderEstimate e;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  bool any = false, all_exact = true;
  for (const auto& [n, r] : best) {
    any = true;
    e.max_error = std::max(e.max_error, r->error);
    if (r->error <= kErrorFloor) continue;
    all_exact = false;
    const double x = std::log(double(n)), y = std::log(r->error);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
    if (e.points++ == 0) e.n_min = n;
    e.n_max = n;
  }
  e.exact = any && all_exact;
  if (e.points >= 2) e.order = -(e.points * sxy - sx * sy) / (e.points * sxx - sx * sx);
  return e;
}

const RunRow* CheapestRun(const std::vector<RunRow>& rows, const std::string& case_name,
                          double level) {
  const RunRow* best = nullptr;
  for (const RunRow& r : rows)
    if (r.case_name == case_name && r.Converged() && std::isfinite(r.error) && r.error <= level &&
        (!best || r.wall_seconds < best->wall_seconds))
      best = &r;
  return best;
}

std::string SummaryTable(const std::vector<RunRow>& rows) {
  std::string s;
  s += Line("%-34s %-8s %-34s %6s %9s %11s\n", "case", "error<=", "fastest solver", "N",
            "tolerance", "time [s]");
  for (const std::string& c : Ordered(rows, true)) {
    for (double level : kLevels) {
      const RunRow* best = CheapestRun(rows, c, level);
      if (best)
        s += Line("%-34s %-8.0e %-34s %6d %9.0e %11.3e\n", c.c_str(), level,
                  best->solver.c_str(), best->elements, best->tolerance, best->wall_seconds);
      else
        s += Line("%-34s %-8.0e %-34s\n", c.c_str(), level, "(none)");
    }
  }
  s += "\nobserved order of convergence (slope of log error vs log N)\n";
  const auto solvers = Ordered(rows, false);
  s += Line("%-34s", "case");
  for (const auto& sv : solvers) s += Line(" %18s", sv.c_str());
  s += "\n";
  for (const std::string& c : Ordered(rows, true)) {
    s += Line("%-34s", c.c_str());
    const auto the_case = MakeCase(c);
    const bool exact_case = the_case && the_case->ExpectedOrder() == 0;
    for (const auto& sv : solvers) {
      const OrderEstimate e = ObservedOrder(rows, c, sv);
      if (exact_case && e.max_error >= 0) s += Line(" %18s", ("exact, err " + Sci(e.max_error)).c_str());
      else if (e.exact) s += Line(" %18s", "exact");
      else if (e.points >= 2) s += Line(" %7.2f (N%4d-%4d)", e.order, e.n_min, e.n_max);
      else s += Line(" %18s", "-");
    }
    s += "\n";
  }
  return s;
}

}  // namespace jb
