// SPDX-License-Identifier: MIT
// The Newton phase of ceres-equilibrium: full steps x <- Retract(x, -J_t^-1 R) on the square
// system of solvers/methods/weak_form_rows.h (J_t = dR/dx_ambient dq/domega, sparse LU), with
// the chord-rotating retraction (models/chord_retraction.h) and the active set of the stops
// updated at every step, deliberately without a merit function (see RunNewton).
#pragma once

#include "solvers/budget.h"
#include "solvers/measure/convergence.h"
#include "solvers/solver.h"

namespace jb {

struct NewtonResult {
  int steps = 0;
  double best_residual = 0;
  long residual_assemblies = 0, jacobian_assemblies = 0;
  StopReason stop = StopReason::kNone;  // why the phase ended
};

// From *x, within `budget` (iterations_before: the iterations already spent); *x is left at the
// iterate of smallest measure. Trajectories are appended to the report.
NewtonResult RunNewton(const Problem& problem, const SolverOptions& options,
                       const ConvergenceMeasure& measure, const Budget& budget,
                       int iterations_before, VecX* x, Report* report);

}  // namespace jb
