// SPDX-License-Identifier: MIT
// newton-rtr (DESIGN.md §3.4): Riemannian trust-region Newton on J_0 with the exact tangent
// stiffness (models/tangent_model.h) plus the curvature of the chord-rotating retraction
// (models/chord_retraction.h), with which it steps.
//
// One iteration at x, in the dimensionless coordinates of solvers/stiffness_factor.h (the
// trust region is a ball |p|_2 <= Delta in positions / L and radians):
//   1. assemble g, H; hold the slides that rest on a stop and are pushed onto it (KKT);
//   2. factor H (sparse LDL^T with inertia). If it is positive definite (on the complement of
//      its rounding-zero modes, solvers/zero_modes.h: a family of equilibria) the Newton correction
//      p_N = -H^-1 g is the convergence measure (solvers/convergence.h): stop when
//      max |p_N| <= tolerance. If also |p_N| <= Delta, p = p_N;
//   3. otherwise the trust-region subproblem min g.p + p.H p / 2, |p| <= Delta, by the shifted
//      factorisations H + lambda I (More-Sorensen): lambda bracketed, then bisected in its
//      logarithm until |p(lambda)| is in [Delta / 2, Delta]; the inertia says which shifts are
//      positive definite, so negative curvature is followed (lambda > -lambda_min). In the hard
//      case (g nearly orthogonal to the negative mode: a compressed column on its straight
//      path) the step is completed to the boundary along the negative mode, from inverse
//      iteration with the last factorisation;
//   4. a slide on its stop that the step pushes outward is held and the step recomputed; a
//      step that would cross a stop is shortened to reach it (fraction to the boundary,
//      solvers/slide_bounds.h); rho = actual / predicted decrease of J_0; the
//      step is accepted when rho > 1/10, Delta shrinks to |p|/4 when rho < 1/4 and doubles
//      when rho > 3/4 at the boundary. Where the predicted decrease is below the rounding of
//      J_0 (~1e-14 |J_0|) a Newton step with a positive definite H is accepted as it is: there
//      Newton converges quadratically and rho is noise.
// This is the "banded factorisation with an inertia-corrected step" option of the issue, not a
// truncated CG: the tangent of a slender beam has a condition number of ~(EA/EI)(L/h)^2, which
// CG cannot take without a preconditioner as good as the factorisation itself, and the
// factorisation of the banded matrix costs O(N).
// Energy descent from any start, hence stable equilibria (the report gives the inertia);
// quadratic convergence near a nondegenerate minimum.
#pragma once

#include "solvers/convergence.h"
#include "solvers/solver.h"

namespace jb {

struct TrustRegionSettings {
  double initial_radius = 0.5;  // dimensionless
  double max_radius = 1e3;
  // Stop (successfully, for a warm start) as soon as the Newton correction is below this and
  // the full Newton step was accepted; 0: only the tolerance stops.
  double handoff = 0;
};

struct TrustRegionResult {
  int iterations = 0;
  bool converged = false;
  std::string stop;
};

// The newton-rtr iteration from *x; the report's trajectories and counts are appended.
TrustRegionResult RunTrustRegion(const Problem& problem, const SolverOptions& options,
                                 const TrustRegionSettings& settings, VecX* x, Report* report);

class NewtonRtrSolver : public Solver {
 public:
  std::string Name() const override { return "newton-rtr"; }
  std::string Description() const override {
    return "Riemannian trust-region Newton, exact sparse tangent stiffness, inertia-corrected "
           "steps (More-Sorensen shifts of the LDL^T)";
  }
  // 5000 steps (it takes 5-6 on two_link_pivot.yaml with EA L^2/EI = 1e4 ... 1e10:
  // docs/solver-performance.md), 600 s.
  SolverCaps Caps() const override { return {5000, 600}; }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;
};

}  // namespace jb
