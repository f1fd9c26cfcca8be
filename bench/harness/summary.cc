// SPDX-License-Identifier: MIT
#include "bench/harness/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>

#include "bench/cases/analytic_case.h"
#include "bench/harness/merge.h"
#include "bench/harness/suite.h"

namespace jb {
namespace {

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

bool Usable(const RunRow& r) { return r.Converged() && std::isfinite(r.error); }

nlohmann::json OrNull(bool present, const nlohmann::json& value) {
  return present ? value : nlohmann::json(nullptr);
}

}  // namespace

const char* ToString(OrderEstimate::Status s) {
  switch (s) {
    case OrderEstimate::Status::kFitted:
      return "fitted";
    case OrderEstimate::Status::kExact:
      return "exact";
    case OrderEstimate::Status::kTooFewPoints:
      return "too_few_points";
    case OrderEstimate::Status::kNoConvergedRun:
      return "no_converged_run";
  }
  return "?";
}

OrderEstimate ObservedOrder(const std::vector<RunRow>& rows, const std::string& case_name,
                            const std::string& method) {
  std::map<int, const RunRow*> best;  // per N: the tightest converged tolerance
  for (const RunRow& r : rows) {
    if (r.case_name != case_name || r.solver != method || !Usable(r)) continue;
    auto& b = best[r.elements];
    if (!b || r.tolerance < b->tolerance) b = &r;
  }
  OrderEstimate e;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [n, r] : best) {
    ConvergencePoint p{n, r->tolerance, r->error, r->error > kErrorFloor, r->index};
    e.mesh_points.push_back(p);
    e.max_error = std::max(e.max_error, r->error);
    if (!p.in_fit) continue;
    const double x = std::log(double(n)), y = std::log(r->error);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    if (e.points++ == 0) e.n_min = n;
    e.n_max = n;
  }
  if (best.empty()) {
    e.status = OrderEstimate::Status::kNoConvergedRun;
  } else if (e.points == 0) {
    e.status = OrderEstimate::Status::kExact;
  } else if (e.points < 2) {
    e.status = OrderEstimate::Status::kTooFewPoints;
  } else {
    e.status = OrderEstimate::Status::kFitted;
    e.order = -(e.points * sxy - sx * sy) / (e.points * sxx - sx * sx);
  }
  return e;
}

const RunRow* CheapestRun(const std::vector<RunRow>& rows, const std::string& case_name,
                          double level) {
  const RunRow* best = nullptr;
  for (const RunRow& r : rows)
    if (r.case_name == case_name && Usable(r) && r.error <= level &&
        (!best || r.wall_seconds < best->wall_seconds))
      best = &r;
  return best;
}

Summary Summarize(std::vector<RunRow> rows) {
  // By index: the order of a suite's expansion, whatever order the rows were written in
  // (--jobs) or merged in, so that a summary does not depend on how it was produced.
  std::stable_sort(rows.begin(), rows.end(),
                   [](const RunRow& a, const RunRow& b) { return a.index < b.index; });
  Summary s;
  s.rows = static_cast<int>(rows.size());
  std::vector<std::string> cases;
  for (const RunRow& r : rows) {
    if (std::find(cases.begin(), cases.end(), r.case_name) == cases.end())
      cases.push_back(r.case_name);
    if (std::find(s.methods.begin(), s.methods.end(), r.solver) == s.methods.end())
      s.methods.push_back(r.solver);
  }
  for (const std::string& c : cases) {
    CaseSummary cs;
    cs.case_name = c;
    if (const auto the_case = MakeCase(c)) cs.expected_order = the_case->ExpectedOrder();
    // A verify entry's rows (bench/harness/suite.h): the discretisation's order. The method's
    // extrapolation is in its label; the expected order is the plain rows' (2).
    if (c.rfind(kVerifyPrefix, 0) == 0) cs.expected_order = 2;
    for (const std::string& m : s.methods) {
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const RunRow& r) {
        return r.case_name == c && r.solver == m;
      });
      if (it == rows.end()) continue;
      cs.methods.push_back(
          {m, it->extrapolate_levels > 0, ObservedOrder(rows, c, m), it->extrapolate_levels});
    }
    for (double level : kAccuracyLevels) {
      CheapestAtLevel at{level, std::nullopt};
      if (const RunRow* best = CheapestRun(rows, c, level)) at.run = *best;
      cs.cheapest.push_back(at);
    }
    s.cases.push_back(cs);
  }
  return s;
}

nlohmann::json SummaryJson(const Summary& s) {
  using nlohmann::json;
  json cases = json::array();
  for (const CaseSummary& c : s.cases) {
    json orders = json::array();
    for (const MethodSummary& m : c.methods) {
      const OrderEstimate& e = m.order;
      json points = json::array();
      for (const ConvergencePoint& p : e.mesh_points)
        points.push_back({{"elements", p.elements},
                          {"tolerance", p.tolerance},
                          {"error", p.error},
                          {"in_fit", p.in_fit},
                          {"index", p.index}});
      orders.push_back({{"method", m.method},
                        {"extrapolate", m.extrapolate},
                        {"extrapolate_levels", m.extrapolate_levels},
                        {"status", ToString(e.status)},
                        {"order", OrNull(e.status == OrderEstimate::Status::kFitted, e.order)},
                        {"fit_points", e.points},
                        {"n_min", OrNull(e.points > 0, e.n_min)},
                        {"n_max", OrNull(e.points > 0, e.n_max)},
                        {"max_error", OrNull(e.max_error >= 0, e.max_error)},
                        {"points", points}});
    }
    json cheapest = json::array();
    for (const CheapestAtLevel& at : c.cheapest) {
      json run = nullptr;
      if (at.run)
        run = {{"method", at.run->solver},       {"elements", at.run->elements},
               {"tolerance", at.run->tolerance}, {"wall_seconds", at.run->wall_seconds},
               {"error", at.run->error},         {"index", at.run->index}};
      cheapest.push_back({{"level", at.level}, {"run", run}});
    }
    cases.push_back(
        {{"case", c.case_name},
         {"expected_order", OrNull(c.expected_order.has_value(), c.expected_order.value_or(0))},
         {"orders", orders},
         {"cheapest", cheapest}});
  }
  return {{"format_version", kSummaryFormatVersion},
          {"source", {{"file", "runs.csv"}, {"rows", s.rows}}},
          {"error_floor", kErrorFloor},
          {"accuracy_levels", kAccuracyLevels},
          {"methods", s.methods},
          {"cases", cases}};
}

std::string SummaryTable(const Summary& sum) {
  std::string s;
  s += Line("%-34s %-8s %-34s %6s %9s %11s\n", "case", "error<=", "fastest solver", "N",
            "tolerance", "time [s]");
  for (const CaseSummary& c : sum.cases) {
    for (const CheapestAtLevel& at : c.cheapest) {
      if (at.run)
        s +=
            Line("%-34s %-8.0e %-34s %6d %9.0e %11.3e\n", c.case_name.c_str(), at.level,
                 at.run->solver.c_str(), at.run->elements, at.run->tolerance, at.run->wall_seconds);
      else
        s += Line("%-34s %-8.0e %-34s\n", c.case_name.c_str(), at.level, "(none)");
    }
  }
  s += Line(
      "\nobserved order of convergence (minus the slope of log error vs log N; errors at or "
      "below the rounding floor %.0e left out; exact: every mesh at the floor; "
      "expected: the case's own kinematics)\n",
      kErrorFloor);
  s += Line("%-34s %8s", "case", "expected");
  for (const auto& m : sum.methods) s += Line(" %18s", m.c_str());
  s += "\n";
  for (const CaseSummary& c : sum.cases) {
    const std::string expected = !c.expected_order        ? "-"
                                 : *c.expected_order == 0 ? "exact"
                                                          : Line("%g", *c.expected_order);
    s += Line("%-34s %8s", c.case_name.c_str(), expected.c_str());
    for (const std::string& m : sum.methods) {
      const auto it = std::find_if(c.methods.begin(), c.methods.end(),
                                   [&](const MethodSummary& x) { return x.method == m; });
      const OrderEstimate* e = it == c.methods.end() ? nullptr : &it->order;
      if (e && e->status == OrderEstimate::Status::kFitted)
        s += Line(" %7.2f (N%4d-%4d)", e->order, e->n_min, e->n_max);
      else if (e && e->status == OrderEstimate::Status::kExact)
        s += Line(" %18s", ("exact, err " + Sci(e->max_error)).c_str());
      else
        s += Line(" %18s", "-");
    }
    s += "\n";
  }
  return s;
}

void WriteSummaryFiles(const std::string& dir, const std::vector<RunRow>& rows) {
  const Summary s = Summarize(rows);
  WriteFileAtomically(dir + "/summary.txt", SummaryTable(s));
  WriteFileAtomically(dir + "/summary.json", SummaryJson(s).dump(2) + "\n");
}

int RunSummary(const std::string& dir, std::ostream& out, std::ostream& err) {
  try {
    const std::string csv = dir + "/runs.csv";
    if (!std::filesystem::is_regular_file(csv)) {
      err << csv << ":0: no runs.csv in the results folder\n";
      return 2;
    }
    const std::vector<RunRow> rows = ReadRunsCsv(csv);
    WriteSummaryFiles(dir, rows);
    out << SummaryTable(Summarize(rows));
    return 0;
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return 2;
  }
}

}  // namespace jb
