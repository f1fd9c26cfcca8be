// SPDX-License-Identifier: MIT
// The subcommands of `jointbench`, one Register* per command. Each command's callback stores
// its exit status (0 converged, 1 not converged, 2 bad input) in CommandStatus().
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

int& CommandStatus();

void RegisterSolveCommand(CLI::App& app);
void RegisterSolversCommand(CLI::App& app);
void RegisterAnalysisCommands(CLI::App& app);  // critical, path
void RegisterRunCommand(CLI::App& app, const std::string& command_line);  // run, cases
void RegisterHarnessCommands(CLI::App& app);   // compare, merge
void RegisterRaceCommand(CLI::App& app, const std::string& command_line);

// The solver of a scene without a `solver:` block and without --solver.
inline constexpr const char* kDefaultSolver = "newton-rtr";

// Solver name and options from the scene's `solver:` block (else kDefaultSolver), overridden by
// the flags given.
struct SolverChoice {
  std::string name;
  SolverOptions options;
};
struct SolverFlags {
  std::string solver, trust_region, linear_solver, integrator, metric;
  double tolerance = 0;
  int max_iterations = 0;
  bool verbose = false, trajectory = false;
  void Add(CLI::App* cmd);
};
// Throws InputError naming the scene file for an unknown solver or invalid options.
SolverChoice ChooseSolver(const Scene& scene, const SolverFlags& flags);

}  // namespace jb
