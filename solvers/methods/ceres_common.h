// SPDX-License-Identifier: MIT
// What the two Ceres solvers share: parameter blocks on the manifold, the linear solver choice,
// the iteration callback on the shared residual.
#pragma once

#include <ceres/ceres.h>

#include "models/energy_model.h"
#include "solvers/measure/convergence.h"
#include "solvers/solver.h"

namespace jb {

// Adds every block of `problem` (pointing into *x) to `ceres_problem`, with the quaternion
// manifold (Plus(q, d) = [cos|d|, sin|d| d/|d|] q: a spatial rotation by 2|d|) and the bounds.
void AddParameterBlocks(const Problem& problem, VecX* x, ceres::Manifold* quaternion_manifold,
                        ceres::Problem* ceres_problem);

// Pointers to the blocks of term t in *x.
std::vector<double*> TermBlockPointers(const Problem& problem, int t, VecX* x);

// The options of both Ceres solvers (their OptionSpecs()), read by CeresOptions.
std::vector<OptionSpec> CeresOptionSpecs();
ceres::Solver::Options CeresOptions(const Problem& problem, const SolverOptions& options);

// Terminates the solve when the convergence measure (solvers/measure/convergence.h) is below the
// tolerance; records trajectories.
class ResidualCallback : public ceres::IterationCallback {
 public:
  ResidualCallback(const ConvergenceMeasure& measure, const VecX* x, const SolverOptions& options,
                   Report* report)
      : measure_(measure), x_(x), options_(options), report_(report) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override;

 private:
  const ConvergenceMeasure& measure_;
  const VecX* x_;
  const SolverOptions& options_;
  Report* report_;
};

void FillFromCeresSummary(const ceres::Solver::Summary& summary, Report* report);

}  // namespace jb
