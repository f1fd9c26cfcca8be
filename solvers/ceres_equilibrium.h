// SPDX-License-Identifier: MIT
// ceres-equilibrium (DESIGN.md §3.2): solves the square system R(x) = 0 of the discrete weak
// form [P] (Theoreme 4.1), the Riemannian gradient of J_0 = J + Q - L (29), one row per tangent
// coordinate, on the product manifold of ceres-energy; the Jacobian is the exact tangent
// stiffness of models/tangent_model.h. It can land on unstable equilibria (a saddle of J_0 is
// a root too); the report says so (its inertia).
//
// Residual (dimensionless, so that the Ceres cost 1/2 |R|^2 compares across scenes): per unknown
// block b, R_b = grad_b J_0 / s_b in the tangent coordinates of models/energy_model.h:
//   position r_n:    d J_0 / d r        (force imbalance, F)     s_b = F_s
//   quaternion q_n:  d J_0 / d omega    (moment imbalance, F L)  s_b = F_s L,  q <- exp(omega) q
//   angle phi:       d J_0 / d phi      (F L)                    s_b = F_s L
//   slide delta:     d J_0 / d delta    (F)                      s_b = F_s
// with F_s = Problem::force_scale(), L = Problem::length_scale(). A slide held at its stop (33)
// keeps its value and its row is dropped (the KKT condition: its imbalance is the stop's
// reaction). Convergence is the shared measure (solvers/convergence.h), not |R|.
//
// Three phases:
//   1. newton-rtr steps (solvers/newton_rtr.h, RunTrustRegion with a handoff) from the start
//      point until the Newton correction is below 1e-3: the globalisation. Plain Newton from the
//      stress-free state overshoots through the stiff axial and shear modes (a rotation applied
//      to positions linearly stretches the links at second order) and, on a pin or under large
//      loads, lands on an upside-down or far equilibrium.
//   2. Newton: full steps x <- Retract(x, -K^-1 g) on the exact tangent (sparse LDL^T), the
//      active set of the stops updated at every step, until the measure reaches the tolerance;
//      a watchdog ends the phase when the measure has not decreased for 10 steps.
//   3. Ceres' trust region (Levenberg-Marquardt, or dogleg with SolverOptions::trust_region ==
//      "dogleg") on 1/2 |R|^2 from the best iterate, only when the watchdog trips.
//      Slides carry Ceres box bounds; a slide pressing on its stop is held there between passes.
//
// Assembly for Ceres. Ceres sums the squared norms of residual blocks, so a row must be the
// nodal SUM of the terms touching the block: the tangent g and K are assembled ONCE per
// evaluation point (a ceres::EvaluationCallback), and one CostFunction per unknown block copies
// its rows, so that Ceres keeps the block-sparse structure of the stiffness.
// The mechanics stay in models/: the term potentials are models/element.h and the JointModel,
// composed as in models/terms.cc.
//
// Manifold. Ceres wants dR/dx in ambient coordinates and applies the manifold's PlusJacobian
// itself (QuaternionManifold: Plus(q, d) = [cos|d|, sin|d| d/|d|] q, omega = 2 d). The row of a
// quaternion block is R_q = P(q)^T g_q / s with P = QuaternionTangentMap (models/energy_model.h)
// evaluated at the same q, so
//   dR_q / dx_c = P(q)^T H_qc / s  +  [c = q] (d P(q)^T / dq) g_q / s,
// the second term, P linear in q, being the columns P(e_k)^T g_q / s, k = 0..3. The Newton phase
// uses the same blocks times dq/domega = P(q) (columns omega, as Retract).
#pragma once

#include <memory>

#include <ceres/problem.h>

#include "solvers/solver.h"

namespace jb {

// The ceres::Problem of the equilibrium form on the parameter vector *x (which must outlive it
// and which Ceres updates): parameter blocks as ceres-energy (AddParameterBlocks), one residual
// block per unknown block in the order of Problem::blocks(), so that rows and columns of its
// Jacobian follow the tangent offsets (Ceres' quaternion columns are d = omega / 2).
class EquilibriumCeresProblem {
 public:
  EquilibriumCeresProblem(const Problem& problem, VecX* x);
  ~EquilibriumCeresProblem();
  EquilibriumCeresProblem(const EquilibriumCeresProblem&) = delete;
  EquilibriumCeresProblem& operator=(const EquilibriumCeresProblem&) = delete;

  ceres::Problem& ceres_problem();
  // Holds slide block b constant at its value (a stop) and zeroes its row, or releases it.
  void Hold(int block);
  void Release(int block);
  bool IsHeld(int block) const;
  // Assemblies of the system: residual only, and residual with the tangent stiffness.
  long num_residual_assemblies() const;
  long num_jacobian_assemblies() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class CeresEquilibriumSolver : public Solver {
 public:
  // newton_phase = false: Ceres' trust region alone (to measure it; see the header comment).
  explicit CeresEquilibriumSolver(bool newton_phase = true) : newton_phase_(newton_phase) {}
  std::string Name() const override { return "ceres-equilibrium"; }
  std::string Description() const override {
    return "Newton on the discrete weak form (the exact sparse tangent) after a newton-rtr "
           "start, then Ceres trust region (lm|dogleg) on the residual if Newton stalls";
  }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;

  bool newton_phase_;
};

}  // namespace jb
