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
//
// With stall_iterations = k > 0 it also ends the solve (stalled() true) once the measure is
// below sqrt(tolerance) and has not halved in k iterations. Near the minimiser a cost of order 1
// cannot resolve a step that lowers the measure further (its change is below the cost's
// rounding): Ceres takes steps that leave the measure where it is, then rejects every step and
// shrinks its region until its own parameter tolerance ends the solve. The caller's Newton
// polish converges from there in one or two steps. The rule ends only a solve that is already
// within the polish's quadratic reach. It ends it as Ceres' USER_SUCCESS, since on SOLVER_ABORT
// Ceres gives back the parameters it started from; the caller must read stalled() before taking
// the status for convergence.
class ResidualCallback : public ceres::IterationCallback {
 public:
  ResidualCallback(const ConvergenceMeasure& measure, const VecX* x, const SolverOptions& options,
                   Report* report, int stall_iterations = 0)
      : measure_(measure),
        x_(x),
        options_(options),
        report_(report),
        stall_iterations_(stall_iterations) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override;

  // True if the last Ceres solve was ended by the stall rule (cleared when the next one starts,
  // and by DisableStall).
  bool stalled() const { return stalled_; }
  // Turns the stall rule off (after a polish that did not converge, Ceres resumes unhindered).
  void DisableStall() {
    stall_iterations_ = 0;
    stalled_ = false;
  }

 private:
  const ConvergenceMeasure& measure_;
  const VecX* x_;
  const SolverOptions& options_;
  Report* report_;
  int stall_iterations_;
  double reference_ = 0;  // the measure when it last halved
  int since_halved_ = 0;  // iterations since then
  bool stalled_ = false;
};

void FillFromCeresSummary(const ceres::Solver::Summary& summary, Report* report);

}  // namespace jb
