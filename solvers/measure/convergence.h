// SPDX-License-Identifier: MIT
// The convergence measure `residual`, the same for every solver:
//
//   residual(x) = max_i |(S^-1 K^-1 g)_i|,   g the tangent gradient of J_0 (29) at x,
//
// the size of the Newton correction in dimensionless coordinates (solvers/linalg/scaling.h:
// positions and slides / L, rotations and angles in rad): "the state is within about
// `residual` of equilibrium". K is the exact tangent stiffness (models/tangent_model.h) where
// its reduced form is positive definite, which is where the Newton correction estimates the
// distance to the equilibrium (to second order); elsewhere (a saddle, a state far from
// equilibrium) K is the fixed SPD stiffness of the scene: the Hessian of the stored energy of
// the unloaded scene in the reference state plus mu I, mu = kMechanismShift times the smallest
// bending stiffness per length (min D_k / L), which makes mechanisms (pivot supports, springs
// down to zero) positive definite and only ever enlarges the measure along them.
// A rounding-zero eigenvalue with a mode that turns the chain rigidly (solvers/linalg/zero_modes.h:
// a neutral mode of a symmetry, a family of equilibria) is not an instability: the inertia
// leaves it out and the correction is the one orthogonal to it.
// At a slide on its stop that the energy pushes outward (the KKT multiplier >= 0) the slide is
// held: its coordinate is removed from K and g (the projected Newton correction).
//
// Why not a force: a nodal force imbalance is resolved only to eps times the stiffness EA L/h,
// so it cannot certify the equilibrium of a stiff or fine model; the correction K^-1 g is
// scale-free. Its rounding floor at EA L^2/EI = 1e10 is held by the ConvergenceMeasure tests
// (tests/solvers/methods/newton_rtr_test.cc). The force imbalance is reported as
// `force_residual` (solvers/measure/force_residual.h).
#pragma once

#include <memory>

#include "models/tangent_model.h"
#include "solvers/linalg/stiffness_factor.h"
#include "solvers/linalg/zero_modes.h"

namespace jb {

struct ConvergenceReport {
  double residual = 0;        // the measure above
  double force_residual = 0;  // ForceResidual (solvers/measure/force_residual.h)
  // Inertia of the reduced tangent at x: negative eigenvalues (0: a stable state, a local
  // minimum of J_0 on K); -1 if the factorisation failed.
  int negative_eigenvalues = -1;
  // Rounding-zero eigenvalues (neutral modes of a symmetry, solvers/linalg/zero_modes.h): not
  // counted in negative_eigenvalues, projected out of the correction.
  int zero_eigenvalues = 0;
  // Which K the residual used: true for the exact tangent, positive definite on the complement
  // of its zero modes.
  bool tangent_positive_definite = false;
  VecX correction;  // S^-1 K^-1 g (dimensionless)
};

// The measure a method took at its final state x, with J_0(x) (Report::final_measure).
struct FinalMeasure {
  VecX x;
  double energy = 0;
  ConvergenceReport report;
};

inline constexpr double kMechanismShift = 1e-6;

class ConvergenceMeasure {
 public:
  explicit ConvergenceMeasure(const Problem& problem);
  ~ConvergenceMeasure();

  const TangentModel& tangent() const { return tangent_; }
  // The measure's factor on the tangent pattern. A method may use it for its own
  // factorisations (its shift weights or metric do not change the measure's, which is
  // unshifted), so that a solve holds one band factor instead of two (53 MB at 6e5 unknowns);
  // Measure factors it anew, so the method factors again after a measure before it solves.
  StiffnessFactor& factor() const { return factor_; }
  // Assembles the tangent at x and measures.
  ConvergenceReport Measure(const VecX& x) const;
  // With g and H already assembled at x (H is the TangentModel's lower triangle).
  ConvergenceReport Measure(const VecX& x, const VecX& g, const SparseMatrix& H) const;

  mutable long num_evaluations = 0;

 private:
  double FallbackCorrection(const VecX& g, const std::vector<int>& held, VecX* c) const;

  const Problem& problem_;
  TangentModel tangent_;
  mutable StiffnessFactor factor_;
  // The fixed SPD stiffness, built on first use.
  mutable ZeroModeFinder zero_modes_;
  mutable std::unique_ptr<StiffnessFactor> fallback_;
  mutable SparseMatrix fallback_matrix_;
};

// The fixed SPD stiffness of the scene of the header, in tangent coordinates, lower triangle on
// the TangentModel pattern: the Hessian of the stored energy of the unloaded scene at the
// reference state plus mu S^-2 (mu = kMechanismShift min D_k / L, S of
// solvers/linalg/stiffness_factor.h), positive definite on every free coordinate. Also the
// `stiffness` metric of gradient-flow-h1.
SparseMatrix ReferenceStiffness(const Problem& problem);

// The largest entry of a dimensionless vector (the measure of a correction).
double MaxNorm(const VecX& v);

}  // namespace jb
