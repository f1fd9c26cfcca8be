// SPDX-License-Identifier: MIT
#include "bench/history/history_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/harness/build_info.h"
#include "bench/harness/run_record.h"
#include "bench/harness/summary.h"

namespace jb {
namespace {

// matplotlib's first colours, one per accuracy level (the paper's figures use the same).
constexpr std::array<const char*, 4> kLevelColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"};
static_assert(kLevelColours.size() == kAccuracyLevels.size());

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string LevelText(double level) { return Format("%.0e", level); }

// A time for people: 3 significant digits in s, ms or µs.
std::string Seconds(double s) {
  if (!std::isfinite(s)) return "n/a";
  if (s >= 1) return Format("%.3g s", s);
  if (s >= 1e-3) return Format("%.3g ms", s * 1e3);
  return Format("%.3g \xc2\xb5s", s * 1e6);
}

std::string ShortRevision(const StoredRun& r) {
  std::string rev = r.revision.size() > 8 ? r.revision.substr(0, 8) : r.revision;
  return r.dirty ? rev + "+dirty" : rev;
}

std::string Day(const std::string& iso) { return iso.size() >= 10 ? iso.substr(0, 10) : iso; }

std::string PointTitle(const History& h, const HistoryPoint& p, double level) {
  const StoredRun& run = h.runs[p.run];
  const RunRow& r = p.cheapest;
  std::ostringstream t;
  t << "error <= " << LevelText(level) << ", run " << run.id << ", revision " << ShortRevision(run)
    << ", " << run.date << "\n"
    << r.solver << ", N = " << r.elements << ", tolerance " << Format("%g", r.tolerance)
    << ", error " << Format("%.3e", r.error) << "\n"
    << "median " << Seconds(r.wall_seconds) << " [" << Seconds(r.wall_seconds_min) << ", "
    << Seconds(r.wall_seconds_max) << "] over " << r.repetitions << " repetition(s), jobs "
    << r.jobs;
  if (p.slower) t << "\nSLOWER than the previous run beyond the noise band";
  if (p.faster) t << "\nfaster than the previous run beyond the noise band";
  if (!p.judged) t << "\ntime not compared with the previous run (no noise band or jobs differ)";
  return t.str();
}

struct Frame {
  double width = 820, height = 320, left = 80, right = 150, top = 24, bottom = 64;
  int columns = 1;
  double log_lo = -6, log_hi = 0;
  double X(int k) const { return left + (k + 0.5) * (width - left - right) / std::max(columns, 1); }
  double Y(double seconds) const {
    const double f = (std::log10(seconds) - log_lo) / (log_hi - log_lo);
    return top + (1 - f) * (height - top - bottom);
  }
};

// A point is drawn when its times can be: finite and positive (a runs.csv edited by hand or
// cut short could hold a 0 or a NaN, which a logarithmic axis cannot place).
bool Drawable(const HistoryPoint& p) {
  const RunRow& r = p.cheapest;
  return p.reached && std::isfinite(r.wall_seconds) && r.wall_seconds > 0 &&
         std::isfinite(r.wall_seconds_min) && r.wall_seconds_min > 0 &&
         std::isfinite(r.wall_seconds_max) && r.wall_seconds_max > 0;
}

void Chart(const History& h, const CaseHistory& c, std::ostringstream& o) {
  Frame f;
  f.columns = static_cast<int>(c.runs.size());
  double lo = INFINITY, hi = 0;
  for (const LevelSeries& s : c.levels)
    for (const HistoryPoint& p : s.points)
      if (Drawable(p)) {
        lo = std::min(lo, std::min(p.cheapest.wall_seconds_min, p.cheapest.wall_seconds));
        hi = std::max(hi, std::max(p.cheapest.wall_seconds_max, p.cheapest.wall_seconds));
      }
  if (hi > 0 && lo > 0) {
    f.log_lo = std::floor(std::log10(lo));
    f.log_hi = std::ceil(std::log10(hi));
    if (f.log_hi <= f.log_lo) f.log_hi = f.log_lo + 1;
  }
  o << "<svg class=\"history-chart\" data-case=\"" << Escape(c.case_name)
    << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width << "\" height=\"" << f.height
    << "\" viewBox=\"0 0 " << f.width << " " << f.height << "\">\n";
  o << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << f.width - f.left - f.right
    << "\" height=\"" << f.height - f.top - f.bottom << "\" fill=\"#fcfcfc\" stroke=\"#999\"/>\n";
  for (int d = static_cast<int>(f.log_lo); d <= static_cast<int>(f.log_hi); ++d) {
    const double y = f.Y(std::pow(10.0, d));
    o << "<line x1=\"" << f.left << "\" x2=\"" << f.width - f.right << "\" y1=\"" << y << "\" y2=\""
      << y << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << f.left - 6 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\" font-size=\"11\">" << Seconds(std::pow(10.0, d)) << "</text>\n";
  }
  for (int k = 0; k < f.columns; ++k) {
    const StoredRun& run = h.runs[c.runs[k]];
    const double x = f.X(k);
    const double y = f.height - f.bottom + 16;
    o << "<text x=\"" << x << "\" y=\"" << y << "\" text-anchor=\"middle\" font-size=\"10\">"
      << Escape(ShortRevision(run)) << "</text><text x=\"" << x << "\" y=\"" << y + 13
      << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#555\">" << Escape(Day(run.date))
      << "</text>\n";
  }
  o << "<text x=\"" << (f.left + f.width - f.right) / 2 << "\" y=\"" << f.height - 6
    << "\" text-anchor=\"middle\" font-size=\"11\">stored runs, in the order added</text>\n";
  o << "<text transform=\"rotate(-90)\" x=\"" << -(f.top + f.height - f.bottom) / 2
    << "\" y=\"14\" text-anchor=\"middle\" font-size=\"11\">cheapest wall time to the level "
       "(median, spread)</text>\n";
  for (size_t l = 0; l < c.levels.size(); ++l) {
    const LevelSeries& s = c.levels[l];
    const char* colour = kLevelColours[l];
    int drawn = 0;
    for (const HistoryPoint& p : s.points) drawn += Drawable(p);
    o << "<g class=\"series\" data-level=\"" << LevelText(s.level) << "\" data-points=\"" << drawn
      << "\">\n";
    // Lines join consecutive runs that both reached the level.
    for (size_t k = 1; k < s.points.size(); ++k) {
      const HistoryPoint& a = s.points[k - 1];
      const HistoryPoint& b = s.points[k];
      if (!Drawable(a) || !Drawable(b)) continue;
      o << "<line x1=\"" << f.X(static_cast<int>(k - 1)) << "\" y1=\""
        << f.Y(a.cheapest.wall_seconds) << "\" x2=\"" << f.X(static_cast<int>(k)) << "\" y2=\""
        << f.Y(b.cheapest.wall_seconds) << "\" stroke=\"" << colour
        << "\" stroke-width=\"1.5\"/>\n";
    }
    for (size_t k = 0; k < s.points.size(); ++k) {
      const HistoryPoint& p = s.points[k];
      const double x = f.X(static_cast<int>(k)) + (static_cast<double>(l) - 1.5) * 3;
      if (p.lost) {
        o << "<text class=\"lost\" x=\"" << x << "\" y=\"" << f.top + 14 + 12 * l
          << "\" text-anchor=\"middle\" font-size=\"14\" fill=\"#d62728\"><title>error &lt;= "
          << LevelText(s.level) << ": not reached by run " << h.runs[p.run].id
          << ", reached by the previous run</title>&#x2715;</text>\n";
        continue;
      }
      if (!Drawable(p)) continue;
      const RunRow& r = p.cheapest;
      o << "<line class=\"band\" x1=\"" << x << "\" x2=\"" << x << "\" y1=\""
        << f.Y(r.wall_seconds_min) << "\" y2=\"" << f.Y(r.wall_seconds_max) << "\" stroke=\""
        << colour << "\" stroke-width=\"2\"/>";
      std::string cls = "point";
      if (p.slower) cls += " slower";
      if (p.faster) cls += " faster";
      o << "<circle class=\"" << cls << "\" data-revision=\"" << Escape(h.runs[p.run].revision)
        << "\" data-seconds=\"" << Format("%.6g", r.wall_seconds) << "\" cx=\"" << x << "\" cy=\""
        << f.Y(r.wall_seconds) << "\" r=\"4\" fill=\"" << colour << "\""
        << (p.slower ? " stroke=\"#d62728\" stroke-width=\"3\"" : "") << "><title>"
        << Escape(PointTitle(h, p, s.level)) << "</title></circle>\n";
    }
    o << "</g>\n";
    const double ly = f.top + 16 + 18 * l;
    const double lx = f.width - f.right + 14;
    o << "<line x1=\"" << lx << "\" x2=\"" << lx + 22 << "\" y1=\"" << ly << "\" y2=\"" << ly
      << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/><text x=\"" << lx + 28 << "\" y=\""
      << ly + 4 << "\" font-size=\"11\">error &#8804; " << LevelText(s.level) << "</text>\n";
  }
  bool any = false;
  for (const LevelSeries& s : c.levels)
    for (const HistoryPoint& p : s.points) any = any || Drawable(p);
  if (!any)
    o << "<text class=\"unreached\" x=\"" << (f.left + f.width - f.right) / 2 << "\" y=\""
      << (f.top + f.height - f.bottom) / 2 << "\" text-anchor=\"middle\" font-size=\"13\" "
      << "fill=\"#555\">no stored run reached error &#8804; " << LevelText(kAccuracyLevels[0])
      << " on this case</text>\n";
  o << "</svg>\n";
}

// "SOLVER, N = 16, tolerance 1e-10, run 3 (REV): error 5e-05 against 5e-07".
std::string RowText(const History& h, const RowRegression& r) {
  const StoredRun& run = h.runs[r.run];
  std::ostringstream o;
  o << Escape(r.now.solver) << ", N = " << r.now.elements << ", tolerance "
    << Format("%g", r.now.tolerance) << ", run " << run.id << " (" << Escape(ShortRevision(run))
    << "): ";
  if (r.lost_convergence)
    o << "no longer converges (" << Escape(r.now.status) << ")";
  else
    o << "error " << Format("%.3e", r.now.error) << " against " << Format("%.3e", r.base.error);
  return o.str();
}

void RegressionList(const History& h, std::ostringstream& o) {
  o << "<h2>Regressions</h2>\n";
  if (h.Regressions() == 0) {
    o << "<p class=\"no-regressions\">None: every time within the noise band of the previous "
         "run, every level kept, no row's error grew beyond its floor.</p>\n";
    return;
  }
  o << "<ul class=\"regressions\">\n";
  for (const CaseHistory& c : h.cases) {
    for (const LevelSeries& s : c.levels)
      for (size_t k = 0; k < s.points.size(); ++k) {
        const HistoryPoint& p = s.points[k];
        if (!p.slower && !p.lost) continue;
        const HistoryPoint& prev = s.points[k - 1];
        const StoredRun& run = h.runs[p.run];
        o << "<li class=\"" << (p.slower ? "slower" : "lost") << "\">" << Escape(c.case_name)
          << ", error &#8804; " << LevelText(s.level) << ", run " << run.id << " ("
          << Escape(ShortRevision(run)) << ", " << Escape(Day(run.date)) << "): ";
        if (p.slower)
          o << "slower, " << Seconds(p.cheapest.wall_seconds) << " ["
            << Seconds(p.cheapest.wall_seconds_min) << ", " << Seconds(p.cheapest.wall_seconds_max)
            << "] against " << Seconds(prev.cheapest.wall_seconds) << " ["
            << Seconds(prev.cheapest.wall_seconds_min) << ", "
            << Seconds(prev.cheapest.wall_seconds_max) << "]";
        else
          o << "level lost (the previous run reached it with " << Escape(prev.cheapest.solver)
            << ", N = " << prev.cheapest.elements << ")";
        o << "</li>\n";
      }
    for (const RowRegression& r : c.rows)
      o << "<li class=\"accuracy\">" << Escape(c.case_name) << ", " << RowText(h, r) << "</li>\n";
  }
  o << "</ul>\n";
}

}  // namespace

std::string HistoryHtml(const History& h, const std::string& db_path) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>jointbench history</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:24px;color:#222}"
       "table{border-collapse:collapse;font-size:13px}"
       "td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}"
       "li.slower,li.lost,li.accuracy,li.row-regression{color:#b00}section.case{margin-top:28px}\n"
    << "</style></head>\n";
  o << "<body data-runs=\"" << h.runs.size() << "\" data-cases=\"" << h.cases.size()
    << "\" data-regressions=\"" << h.Regressions() << "\">\n";
  o << "<h1>jointbench performance history</h1>\n<p>" << h.runs.size() << " stored run(s), "
    << h.cases.size() << " case(s), " << h.Regressions() << " regression(s). Database "
    << Escape(db_path) << "; page written " << Escape(NowIso8601()) << " by "
    << Escape(VersionLine()) << ".</p>\n";
  o << "<p>Per case and accuracy level, the cheapest converged run whose error is at most the "
       "level, over every method of the run; its bar is the spread of its timed repetitions. "
       "A point is <b>slower</b> when its fastest repetition is slower than the previous "
       "run's slowest (judged with at least 2 repetitions each and equal jobs).</p>\n";
  o << "<h2>Runs</h2>\n<table class=\"runs\"><tr><th>run</th><th>revision</th><th>version</th>"
       "<th>date</th><th>suite</th><th>rows</th><th>machine</th><th>source</th></tr>\n";
  for (const StoredRun& r : h.runs) {
    const std::string machine = r.provenance.is_object() && r.provenance.contains("machine") &&
                                        r.provenance["machine"].is_string()
                                    ? r.provenance["machine"].get<std::string>()
                                    : "unknown";
    o << "<tr><td>" << r.id << "</td><td title=\"" << Escape(r.revision) << "\">"
      << Escape(ShortRevision(r)) << "</td><td>" << Escape(r.version) << "</td><td>"
      << Escape(r.date) << "</td><td>" << Escape(r.suite) << "</td><td>" << r.rows.size()
      << "</td><td>" << Escape(machine) << "</td><td>" << Escape(r.source) << "</td></tr>\n";
  }
  o << "</table>\n";
  RegressionList(h, o);
  for (const CaseHistory& c : h.cases) {
    o << "<section class=\"case\" id=\"case-" << Escape(c.case_name) << "\"><h2>"
      << Escape(c.case_name) << "</h2>\n";
    Chart(h, c, o);
    if (!c.rows.empty()) {
      o << "<ul class=\"case-accuracy\">\n";
      for (const RowRegression& r : c.rows)
        o << "<li class=\"row-regression\">" << RowText(h, r) << "</li>\n";
      o << "</ul>\n";
    }
    o << "</section>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace jb
