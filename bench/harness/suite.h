// SPDX-License-Identifier: MIT
// A benchmark suite (docs/scenes.md#suite-files): which cases and scenes, which solvers with
// which options, a mesh ladder, a tolerance ladder, repetitions. Read from YAML with the scene
// files' error style (FILE:LINE: key 'x': ...), or built in (DefaultSuite, QuickSuite).
//
// YAML keys:
//   name: my-suite
//   cases: all | [case names]          (see `jointbench cases`)
//   scenes: [scene files]              (optional; paths relative to the suite file's folder)
//   scene_reference: none | shooting   (scenes' error: nan, or the tip against shooting)
//   verify: [scene files]              (optional; each verified by its manufactured solution,
//                                       bench/verify/manufactured.h: rows with case
//                                       "verify:PATH", error the largest nodal position error
//                                       / L at N, so that the summary fits their order)
//   solvers: [NAME | {name, label, max_elements, extrapolate, kinematics, OPTION: VALUE...}]
//                                       (all when omitted)
//   An entry's options are those its solver declares (`jointbench solvers`: trust_region,
//   linear_solver, integrator, metric, ...) and max_iterations, max_seconds; an option of
//   another solver is an error naming the entry's solver and its options.
//   extrapolate: true (or 2) gives Richardson rows (AnalyticCase::RunExtrapolated: N and 2N,
//   the error of the extrapolated state, the time of both), labelled NAME+extrapolate;
//   extrapolate: 3 solves N, 2N and 4N (order 6), labelled NAME+extrapolate3; runs.csv has
//   extrapolate = 1 and extrapolate_levels = 2 or 3. kinematics: midpoint | helicoidal solves every
//   case and scene with those kinematics (docs/design.md) instead of its own, labelled
//   NAME+helicoidal. meshes: [8, 16, ...]               elements per beam (scenes: --elements)
//   tolerances: [1.0e-4, ...]
//   repetitions: 1                     timed repetitions; the median is reported
//   warmup: true                       an untimed run first (when repetitions > 1)
//   max_seconds: 30                    per run, unless a solver entry says otherwise
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "solvers/solver.h"

namespace jb {

struct SuiteSolver {
  std::string name;   // registry name
  std::string label;  // the `solver` column (default: name, plus "-dogleg" for dogleg)
  SolverOptions options;
  int max_elements = 1 << 30;  // meshes above this are not run with this solver
  // Richardson levels: 0 none, 2 (N, 2N) or 3 (N, 2N, 4N); rows have the extrapolated error.
  int extrapolate_levels = 0;
  std::string kinematics;  // "" (each case's or scene's own), "midpoint" or "helicoidal"
};

struct Suite {
  std::string name;
  std::string file;                  // "" when built in
  std::vector<std::string> plugins;  // `plugins:`, resolved, loaded when the suite was read
  std::vector<std::string> cases;
  std::vector<std::string> scenes;
  std::vector<std::string> verify;  // scene files, verified (rows "verify:PATH")
  std::vector<SuiteSolver> solvers;
  std::vector<int> meshes;
  std::vector<double> tolerances;
  int repetitions = 1;
  bool warmup = true;
  // "" (scene rows have error nan) or "shooting": a scene row's error is |dr_tip| / L of its
  // last beam against the shooting reference of the scene (nan where the shooting fails).
  std::string scene_reference;

  nlohmann::json ToJson() const;
};

// NAME, then -VALUE for each option of the solver marked `label` that is not at its default
// (-dogleg, -explicit, -stiffness), +KINEMATICS, +extrapolate (+extrapolate3) as the entry sets
// them.
std::string DefaultSolverLabel(const SuiteSolver& s);

Suite ReadSuiteFile(const std::string& path);  // throws InputError
Suite ReadSuiteString(const std::string& yaml, const std::string& file_label);
Suite DefaultSuite();  // every case x every solver, meshes 8..1024, tolerances 1e-4..1e-12
Suite QuickSuite();    // small, for CI (under 2 minutes)

// One run of the expanded suite, in a deterministic order (index).
struct RunSpec {
  int index = 0;
  std::string case_name;  // a case name, or a scene path when scene = true
  bool scene = false;
  int solver = 0;  // into Suite::solvers
  int elements = 0;
  double tolerance = 0;
  bool verify = false;  // case_name is "verify:" + a scene path (kVerifyPrefix)
};
inline constexpr const char* kVerifyPrefix = "verify:";
std::vector<RunSpec> ExpandSuite(const Suite& suite);

}  // namespace jb
