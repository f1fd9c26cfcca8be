// SPDX-License-Identifier: MIT
// ceres-equilibrium: solves the square system R(x) = 0 of the discrete weak form [P]
// (Theoreme 4.1), the Riemannian gradient of J_0 = J + Q - L (29), one dimensionless row per
// tangent coordinate (solvers/methods/weak_form_rows.h), on the product manifold of
// ceres-energy; the Jacobian is the exact tangent stiffness. A saddle of J_0 is a root too: it
// can land on unstable equilibria, and the report says so (its inertia). A slide held on its
// stop (33) keeps its value and its row is dropped (KKT: its imbalance is the stop's reaction).
// Convergence is the shared measure (solvers/measure/convergence.h), not |R|.
//
// Three phases, within one Budget:
//   1. newton-rtr steps (solvers/methods/trust_region.h, with a handoff) from the start point
//      until the Newton correction is below 1e-3: the globalisation. Plain Newton from the
//      stress-free state overshoots through the stiff axial and shear modes and, on a pin or
//      under large loads, lands on an upside-down or far equilibrium;
//   2. Newton (solvers/methods/equilibrium_newton.h) until the measure reaches the tolerance;
//      a watchdog ends the phase when the measure has not decreased for 10 steps;
//   3. Ceres' trust region (Levenberg-Marquardt, or dogleg with trust_region = dogleg) on
//      1/2 |R|^2 (solvers/methods/equilibrium_ceres_problem.h) from the best iterate, only when
//      the watchdog trips, in passes of the active set of the stops.
#pragma once

#include "solvers/solver.h"

namespace jb {

class CeresEquilibriumSolver : public Solver {
 public:
  // newton_phase = false: Ceres' trust region alone (to measure it; see the header comment).
  explicit CeresEquilibriumSolver(bool newton_phase = true) : newton_phase_(newton_phase) {}
  std::string Name() const override { return "ceres-equilibrium"; }
  std::string Description() const override {
    return "Newton on the discrete weak form (the exact sparse tangent) after a newton-rtr "
           "start, then Ceres trust region (lm|dogleg) on the residual if Newton stalls";
  }
  std::vector<OptionSpec> OptionSpecs() const override;

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;

  bool newton_phase_;
};

}  // namespace jb
