// SPDX-License-Identifier: MIT
// The subcommands of `jointbench`, one Register* per command. Each command's callback stores
// its exit status (0 converged, 1 not converged, 2 bad input) in CommandStatus().
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

int& CommandStatus();

void RegisterSolveCommand(CLI::App& app);
void RegisterSolversCommand(CLI::App& app);
void RegisterJointsCommand(CLI::App& app);     // bench/cli/joints_command.cc
void RegisterAnalysisCommands(CLI::App& app);  // critical, path
void RegisterRunCommand(CLI::App& app, const std::string& command_line);  // run, cases
void RegisterHarnessCommands(CLI::App& app);                              // compare, merge
void RegisterRaceCommand(CLI::App& app, const std::string& command_line);
void RegisterVerifyCommand(CLI::App& app);   // bench/cli/verify_command.cc
void RegisterHistoryCommand(CLI::App& app);  // bench/cli/history_command.cc

// The solver of a scene without a `solver:` block and without --solver.
inline constexpr const char* kDefaultSolver = "newton-rtr";

// Solver name and options from the scene's `solver:` block (else kDefaultSolver), overridden by
// the flags given.
struct SolverChoice {
  std::string name;
  SolverOptions options;
};
// The solver flags of solve, critical and path, and Python's keyword arguments: --solver, and
// one flag per option of DeclaredOptions(kCommandLineScope) (the common options of the command
// line, then every registered solver's own), `--` + name with '_' -> '-'; a bool option is a
// flag without a value.
struct SolverFlags {
  std::string solver;
  // The options given, by option name (not flag): their text as given ("true" for a bool
  // flag), checked by ChooseSolver.
  std::map<std::string, std::string> given;
  void Add(CLI::App* cmd);  // the callbacks write into `given`: *this must outlive cmd's parse
};
// Throws InputError naming the scene file for an unknown solver, an option value that is not
// allowed, or an option (of the scene's block or a flag) that the chosen solver does not declare.
SolverChoice ChooseSolver(const Scene& scene, const SolverFlags& flags);

// `jointbench solvers`: every solver, its description and default caps and its options (type,
// allowed values, default, doc), then the common options; with markdown, the options as the
// table of docs/solvers.md.
std::string SolversListing(bool markdown = false);

}  // namespace jb
