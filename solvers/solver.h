// SPDX-License-Identifier: MIT
// Solver: the extension point for an equilibrium solver (DESIGN.md §3). Every solver takes the
// same assembled problem and returns the same report.
//
// Contract: Solve(problem, options, x) starts from *x (a point of the manifold; the reference
// state when the caller has nothing better), leaves the final iterate in *x, and fills a Report
// whose `residual` is EquilibriumResidual (solvers/residual.h) at that iterate, so that a
// tolerance means the same for every solver; status kConverged iff residual <= tolerance.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/problem.h"

namespace jb {

struct SolverOptions {
  double tolerance = 1e-10;        // on the dimensionless equilibrium residual
  int max_iterations = 2000;
  double max_seconds = 600;
  bool record_trajectory = false;  // residual and energy after every iteration
  std::string trust_region = "lm";      // ceres-*: lm | dogleg
  std::string linear_solver = "auto";   // ceres-*: auto | dense-qr | sparse-cholesky
  bool verbose = false;

  bool IsValid(std::string* error) const;
};

enum class SolverStatus { kConverged, kMaxIterations, kMaxTime, kFailed, kInvalidInput };
std::string ToString(SolverStatus s);

struct Report {
  std::string solver;
  SolverStatus status = SolverStatus::kFailed;
  std::string message;
  int iterations = 0;
  long energy_evaluations = 0, gradient_evaluations = 0, jacobian_evaluations = 0;
  double wall_seconds = 0, cpu_seconds = 0;
  double energy = 0;     // J_0 at the final iterate
  double residual = 0;   // EquilibriumResidual at the final iterate
  double quaternion_drift = 0, bound_violation = 0;
  std::vector<double> residual_trajectory, energy_trajectory;

  bool converged() const { return status == SolverStatus::kConverged; }
  std::string BriefReport() const;
  std::string FullReport() const;
  nlohmann::json ToJson() const;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string Name() const = 0;
  virtual std::string Description() const = 0;
  // Validates the options, runs, and fills the common report fields (residual, drift, times).
  Report Solve(const Problem& problem, const SolverOptions& options, VecX* x) const;

 private:
  virtual void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                       Report* report) const = 0;
};

// Registry (solvers/registry.cc): the names of DESIGN.md §3.
std::vector<std::string> SolverNames();
std::unique_ptr<Solver> MakeSolver(const std::string& name);  // nullptr if unknown

}  // namespace jb
