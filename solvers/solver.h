// SPDX-License-Identifier: MIT
// Solver: the extension point for an equilibrium solver (docs/design.md). Every solver takes the
// same assembled problem and returns the same report.
//
// Contract: Solve(problem, options, x) starts from *x (a point of the manifold; the reference
// state when the caller has nothing better), leaves the final iterate in *x, and fills a Report
// whose `residual` is the convergence measure of solvers/measure/convergence.h at that iterate (the
// size of the Newton correction, dimensionless), so that a tolerance means the same for every
// solver; status kConverged iff residual <= tolerance. The report also says whether the state
// is stable (the inertia of the reduced tangent stiffness).
// Caps: max_iterations = 0 and max_seconds = 0 mean the solver's own defaults (Caps()), which
// are those under which it converges on the example scenes.
// Options: a solver declares its own in OptionSpecs() (solvers/solver_options.h), one line each;
// everything that takes options (scenes, suites, flags, Python, `jointbench solvers`) is made
// from those declarations and the registry below.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/problem.h"
#include "solvers/solver_options.h"

namespace jb {

// kInterrupted: stopped by a cancel request (solvers/cancel.h), the state as far as it got.
enum class SolverStatus {
  kConverged,
  kMaxIterations,
  kMaxTime,
  kFailed,
  kInvalidInput,
  kInterrupted
};
std::string ToString(SolverStatus s);

struct FinalMeasure;  // solvers/measure/convergence.h

struct Report {
  std::string solver;
  SolverStatus status = SolverStatus::kFailed;
  std::string message;
  int iterations = 0;
  long energy_evaluations = 0, gradient_evaluations = 0, jacobian_evaluations = 0;
  double wall_seconds = 0, cpu_seconds = 0;
  double energy = 0;  // J_0 at the final iterate
  double residual =
      0;  // the convergence measure at the final iterate (solvers/measure/convergence.h)
  double force_residual =
      0;  // the largest nodal imbalance / F_s (solvers/measure/force_residual.h)
  // Inertia of the reduced tangent stiffness at the final iterate: -1 if it could not be
  // factored; 0 means a stable equilibrium (a local minimum of J_0 on K).
  int negative_eigenvalues = -1;
  // Rounding-zero eigenvalues there (solvers/linalg/zero_modes.h): neutral modes of a symmetry, not
  // counted above; the state is one of a family of equilibria.
  int zero_eigenvalues = 0;
  double quaternion_drift = 0, bound_violation = 0;
  std::vector<double> residual_trajectory, energy_trajectory;
  // Set by a method whose last step took the convergence measure at the state it returns (the
  // same measure on the same state, gradient and tangent): Solver::Solve then reports it instead
  // of assembling and factoring again. Not part of the report's output. (A new member changes
  // the layout a plug-in sees: raise JB_PLUGIN_ABI_LAYOUT, models/plugin.h.)
  std::shared_ptr<const FinalMeasure> final_measure;
  // The one-off warm-up before the first solve of this solver (per kinematics) in the process
  // (solvers/warm_up.h), in seconds, not counted in wall_seconds; 0 on later solves.
  double setup_seconds = 0;

  bool converged() const { return status == SolverStatus::kConverged; }
  // Adds other's iterations, evaluation counts and times (a solve made of several solves).
  void AddCounts(const Report& other);
  std::string BriefReport() const;
  std::string FullReport() const;
  nlohmann::json ToJson() const;
};

// The report of a solve made of several in turn (the levels of an extrapolation): the last
// one's, with the counts and times of every one added (Report::AddCounts), and the status and
// message of the first that did not converge. `reports` must not be empty.
Report CombineReports(const std::vector<Report>& reports);

struct SolverCaps {
  int max_iterations;
  double max_seconds;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string Name() const = 0;
  virtual std::string Description() const = 0;
  // The default iteration and time caps (SolverOptions 0 = these).
  virtual SolverCaps Caps() const { return {2000, 600}; }
  // The caps for these options (a solver whose options change its pace, e.g. the flows'
  // integrator); Caps() by default. `options` has every declared option set (see Solve).
  virtual SolverCaps CapsFor(const SolverOptions& /*options*/) const { return Caps(); }
  // The solver's own options, beyond CommonOptionSpecs(): one OptionSpec each.
  virtual std::vector<OptionSpec> OptionSpecs() const { return {}; }
  // CommonOptionSpecs(), then OptionSpecs().
  std::vector<OptionSpec> AllOptionSpecs() const;
  // Whether the common options are in range and every entry of options.values is an option of
  // this solver with an allowed value; else *error says which (naming this solver, its options,
  // and the solvers that do have an option it does not).
  bool CheckOptions(const SolverOptions& options, std::string* error) const;
  // The options with the defaults of OptionSpecs() for those not set.
  SolverOptions WithDefaults(const SolverOptions& options) const;
  // Validates the options (CheckOptions), sets the defaults of the declared options that are
  // not set, runs, and fills the common report fields (residual, drift, times).
  Report Solve(const Problem& problem, const SolverOptions& options, VecX* x) const;

 private:
  virtual void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                       Report* report) const = 0;
};

// The registry (solvers/registry.cc, which registers the built-in solvers, one line each).
using SolverFactory = std::function<std::unique_ptr<Solver>()>;
// Adds a solver after those registered. Throws std::logic_error if the name is taken, if the
// factory's solver has another Name(), or if its OptionSpecs() are inconsistent: a name that is
// not snake_case or repeats a common option or one of its own, a default that its own spec does
// not allow, or an option of another solver with the same name but another type, choices or
// range (a name means one thing on every front end).
void RegisterSolver(const std::string& name, SolverFactory factory);
bool UnregisterSolver(const std::string& name);  // for tests; false if not registered
// In registration order: ceres-energy, ceres-equilibrium, gradient-flow-l2, gradient-flow-h1,
// newton-rtr, then any registered later.
std::vector<std::string> SolverNames();
std::unique_ptr<Solver> MakeSolver(const std::string& name);  // nullptr if unknown

// An option of the registered solvers: its spec (that of the first solver declaring it), and
// the solvers that declare it (empty for a common option).
struct DeclaredOption {
  OptionSpec spec;
  std::vector<std::string> solvers;
};
// The common options in `scope` (OptionScope bits), then the solvers' own (every scope), each
// once, in the order of SolverNames() and of each solver's OptionSpecs().
std::vector<DeclaredOption> DeclaredOptions(unsigned scope = kEveryScope);
// The message for an option `option` given to `solver` that does not declare it: "metric is
// not an option of newton-rtr (its options: tolerance, ...); metric is an option of
// gradient-flow-h1".
std::string NotAnOptionMessage(const std::string& option, const Solver& solver);

}  // namespace jb
