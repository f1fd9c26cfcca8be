// SPDX-License-Identifier: MIT
// The trust-region core shared by newton-rtr and by the start of ceres-equilibrium: Riemannian
// trust-region Newton on J_0 (29) with the exact tangent stiffness K (models/tangent_model.h)
// plus the curvature C of the chord-rotating retraction (models/chord_retraction.h), with which
// it steps.
//
// One iteration at x, in the dimensionless coordinates of solvers/linalg/scaling.h (the trust
// region is a ball |p|_w <= Delta in positions / L and radians, w = MeshWeights):
//   1. assemble g, K and H = K + C; hold the slides on a stop that the energy pushes outward
//      (the KKT rule, solvers/stops/slide_stops.h);
//   2. factor H (LDL^T with inertia, solvers/linalg/stiffness_factor.h). If it is positive
//      definite, or positive definite on the complement of its rounding-zero modes
//      (solvers/linalg/zero_modes.h: a family of equilibria), take the Newton correction
//      p_N = -H^-1 g. When max |p_N| <= 10 tolerance, the convergence measure
//      (solvers/measure/convergence.h, on K alone) decides the stop. If |p_N| <= Delta, p = p_N;
//   3. otherwise solve the subproblem min g.p + p.H p / 2, |p| <= Delta, by shifted
//      factorisations H + lambda W (More-Sorensen) until |p(lambda)| is in [Delta / 2, Delta]:
//      each positive definite shift gives Newton's step on the secular equation
//      1/|p(lambda)| = 1/(3 Delta / 4) (one more solve with its factor), taken where it falls
//      inside the bracket of lambda, which is otherwise widened tenfold or bisected in its
//      logarithm; the inertia says which shifts are positive definite, so negative curvature is
//      followed. In the hard case (g nearly
//      orthogonal to the negative mode: a compressed column on its straight path) the step is
//      completed to the boundary along the negative mode, from inverse iteration;
//   4. a slide on its stop that the step pushes outward is held and the step recomputed; a
//      step that would cross a stop is shortened to reach it (the fraction to the boundary);
//      rho = actual / predicted decrease of J_0; the step is accepted when rho > 1/10; Delta
//      shrinks to |p|/4 when rho < 1/4 and doubles when rho > 3/4 at the boundary. Where the
//      predicted decrease is below the rounding of J_0, 1024 eps max(|J_0|, F_s L) (a sum of
//      nearly cancelling terms is resolved to eps times their size, not eps |J_0|), a Newton
//      step of a positive definite H is accepted as it is: rho is noise there, and Newton
//      converges quadratically. After an accepted Newton step, a Newton step's trial point is
//      linearised at once (step 1 at the trial point, its J_0 read off the assembly), which
//      saves the energy pass where the step is accepted, as it is but for rare exceptions; a
//      rejected one is linearised at x again. The iterates are those of the plain order, to
//      the rounding between the assembly's J_0 and gradient (four elements per register) and
//      the energy and gradient passes'.
// A factorisation, not a truncated CG: the tangent of a slender beam has a condition number of
// about (EA/EI)(L/h)^2, which CG cannot take without a preconditioner as good as the
// factorisation itself, and the banded factorisation costs O(N).
// Stops: kConverged, kHandoff (TrustRegionSettings::handoff), the Budget's caps,
// kNonFinite (the gradient, the step or the measure), kTrustRegionCollapsed (Delta < 1e-15).
#pragma once

#include "solvers/budget.h"
#include "solvers/solver.h"

namespace jb {

class ConvergenceMeasure;

struct TrustRegionSettings {
  double initial_radius = 0.5;  // dimensionless
  double max_radius = 1e3;
  // Stop (successfully, for a warm start) as soon as the Newton correction is below this and
  // the full Newton step was accepted; 0: only the tolerance stops.
  double handoff = 0;
};

struct TrustRegionResult {
  int iterations = 0;
  StopReason stop = StopReason::kNone;  // kConverged, kHandoff, a cap, or a failure
};

// The iteration from *x, within `budget` (iterations_before: the iterations the solve has
// already spent); the report's trajectories and counts are appended. `measure`: the caller's
// convergence measure of `problem`, whose tangent model and factor the iteration then uses
// (one of each per solve for a method that goes on after it); null: its own.
TrustRegionResult RunTrustRegion(const Problem& problem, const SolverOptions& options,
                                 const TrustRegionSettings& settings, const Budget& budget,
                                 int iterations_before, VecX* x, Report* report,
                                 const ConvergenceMeasure* measure = nullptr);

}  // namespace jb
