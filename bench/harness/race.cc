// SPDX-License-Identifier: MIT
#include "bench/harness/race.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench/harness/summary.h"
#include "models/scene/scene_error.h"

namespace jb {

Suite RaceSuite(bool quick) {
  Suite s;
  s.name = quick ? "race-quick" : "race";
  s.cases = {"curved-cantilever-45-600-ks", "pure-bending-72", "elastica-60", "two-link-pivot"};
  // Largest N per solver: newton-rtr's 256 (2N = 512 extrapolated) reaches the rounding floor;
  // the others are slower per N, and their large meshes would only lengthen the run.
  const std::vector<std::pair<std::string, int>> solvers =
      quick ? std::vector<std::pair<std::string, int>>{{"newton-rtr", 16}, {"ceres-energy", 16}}
            : std::vector<std::pair<std::string, int>>{{"newton-rtr", 256},
                                                       {"ceres-equilibrium", 256},
                                                       {"gradient-flow-h1", 128},
                                                       {"gradient-flow-l2", 128},
                                                       {"ceres-energy", 64}};
  for (const auto& [name, max_n] : solvers)
    for (const char* kin : {"", "helicoidal"})
      for (int extrapolate : {0, 2, 3}) {
        SuiteSolver ss;
        ss.name = name;
        // Three levels solve up to 4N: capped at half the mesh of the others (the same finest).
        ss.max_elements = extrapolate == 3 ? std::max(1, max_n / 2) : max_n;
        ss.kinematics = kin;
        ss.extrapolate_levels = extrapolate;
        ss.options.max_seconds = 20;
        ss.label = DefaultSolverLabel(ss);
        s.solvers.push_back(ss);
      }
  s.meshes =
      quick ? std::vector<int>{1, 2, 4, 8, 16} : std::vector<int>{1, 2, 4, 8, 16, 32, 64, 128, 256};
  s.tolerances = {1e-6, 1e-9, 1e-12};
  s.repetitions = quick ? 3 : 11;
  s.warmup = true;
  return s;
}

ReferencePoints ReadReferencePoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the reference file");
  ReferencePoints ref;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    ref.name = j.at("name").get<std::string>();
    for (const auto& [c, points] : j.at("cases").items())
      for (const auto& p : points) {
        ReferencePoint rp{p.at("error").get<double>(), p.at("seconds").get<double>()};
        if (!(rp.error > 0) || !(rp.seconds > 0))
          throw InputError(path, 0, "cases." + c, "error and seconds must be positive");
        ref.cases[c].push_back(rp);
      }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "",
                     std::string("expected {\"name\", \"cases\": {CASE: [{\"error\", "
                                 "\"seconds\"}]}}: ") +
                         e.what());
  }
  return ref;
}

namespace {

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string Time(double seconds) { return Fmt("%.3g ms", 1e3 * seconds); }

}  // namespace

std::string RaceTable(const std::vector<RunRow>& rows, const ReferencePoints& reference) {
  const std::string ref = reference.name.empty() ? "reference" : reference.name;
  std::string s = "| case | error ≤ | cheapest method | N | tolerance | time (median) | " + ref +
                  " | " + ref + " / jointbench |\n|---|---|---|---|---|---|---|---|\n";
  // The cheapest runs of the summary (summary.h: its accuracy levels, the same in summary.json).
  for (const CaseSummary& cs : Summarize(rows).cases) {
    const std::string& c = cs.case_name;
    const auto it = reference.cases.find(c);
    for (const CheapestAtLevel& at : cs.cheapest) {
      const double level = at.level;
      const RunRow* best = at.run ? &*at.run : nullptr;
      double ref_time = -1;
      if (it != reference.cases.end())
        for (const ReferencePoint& p : it->second)
          if (p.error <= level && (ref_time < 0 || p.seconds < ref_time)) ref_time = p.seconds;
      s += "| " + c + " | " + Fmt("%.0e", level) + " | ";
      if (best)
        s += best->solver + " | " + std::to_string(best->elements) + " | " +
             Fmt("%.0e", best->tolerance) + " | " + Time(best->wall_seconds) + " | ";
      else
        s += "(none) | | | | ";
      s += ref_time > 0 ? Time(ref_time) : std::string("—");
      s += " | ";
      s += best && ref_time > 0 ? Fmt("%.3g", ref_time / best->wall_seconds) : std::string("—");
      s += " |\n";
    }
  }
  return s;
}

}  // namespace jb
