// SPDX-License-Identifier: MIT
// The exact tangent stiffness of an assembled problem (docs/design.md), shared by newton-rtr,
// ceres-equilibrium, the convergence measure and buckling.
//
// Contract. At a point x of the manifold, with the retraction of models/problem.h (positions
// and scalars add, q <- exp(omega) q), let F(xi) = J_0(Retract(x, xi)). Then
//   Gradient(x) = grad F(0)   (the same numbers as EnergyModel::Gradient),
//   Assemble(x) = grad F(0) and Hess F(0),
// Hess F(0) symmetric, sparse, in the tangent coordinates (chain order: banded). At an
// equilibrium it is the Riemannian Hessian of J_0 on K; elsewhere it is the exact second-order
// model of the pull-back, which is what a Riemannian trust region wants.
//
// How. Each term's gradient is analytic in its tangent coordinates (models/element_gradient.h;
// JointModel::PullBack and PotentialGradient; the support's fixed axis). An interior element's
// Hessian is models/element_hessian.h (closed forms), four consecutive elements at once in the
// lanes of ElementHessianLanes where their branches agree (scattered from the lanes). The first
// element of a beam, whose node 0 is the support's or a joint's frame, chains that closed form
// through the frame's tangent map and differentiates only the pull-back (tangent_model.cc,
// ChainedElementHessian). A joint's or the support's own term is one level of forward
// differentiation (ceres::Jet) of its gradient along xi: with G(xi) the tangent gradient at
// Retract(x, xi), grad F(xi) = J_l(xi_q)^T G(xi) block by block for the rotations (exp(xi + t e) =
// exp(t J_l(xi) e) exp(xi) + O(t^2)), so Hess F(0) = d/dxi [J_l(xi)^T G(xi)] at 0. No nested jets.
//
// Storage: the lower triangle of a compressed-column matrix whose pattern is fixed at
// construction (every pair of tangent coordinates that share a term); Assemble only writes
// values. Use H.selfadjointView<Eigen::Lower>() for products.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

#include "models/problem.h"
#include "models/sparsity_pattern.h"

namespace jb {

struct Lanes;  // models/lanes.h

class TangentModel {
 public:
  explicit TangentModel(const Problem& problem);

  const Problem& problem() const { return problem_; }
  // J_0(x) alone, the sum of the terms' potentials (ChainPotential, models/terms.h): the same
  // numbers as EnergyModel::Energy, with no per-term object (a trust region's trial points).
  double Energy(const VecX& x) const;
  // J_0(x) (from the reference configuration, as EnergyModel) and its tangent gradient.
  double Gradient(const VecX& x, VecX* gradient) const;
  // J_0(x), the gradient and the lower triangle of the Hessian, in place of *H's values (*H
  // takes the pattern on first use).
  double Assemble(const VecX& x, VecX* gradient, SparseMatrix* H) const;
  // The fixed pattern (lower triangle, no values).
  const SparsityPattern& pattern() const { return pattern_; }

  mutable long num_energy_evaluations = 0;
  mutable long num_gradient_evaluations = 0;
  mutable long num_hessian_evaluations = 0;

 private:
  double RawGradient(const VecX& x, VecX* gradient, SparseMatrix* H) const;
  // Adds term t's local gradient gt (and Hessian Ht, symmetric, row-major, unless null) into g
  // and H.
  void Scatter(const PatternView& pattern, size_t t, const double* gt, const double* Ht, VecX* g,
               SparseMatrix* H) const;
  // The same for interior element t from lane L of ElementHessianLanes' output, an element of
  // consecutive columns (consecutive_term_).
  template <int L>
  void ScatterLane(const PatternView& pattern, size_t t, const Lanes* g4, const Lanes* H4, VecX* g,
                   SparseMatrix* H) const;

  const Problem& problem_;
  SparsityPattern pattern_;
  // Per term, the global tangent index of each local tangent coordinate; flat, term by term:
  // term t's are index_[index_begin_[t] .. index_begin_[t + 1]) (allocated once).
  std::vector<int> index_, index_begin_;
  // 1 where a term's tangent indices are consecutive and its columns' rows too (Scatter's runs)
  std::vector<char> consecutive_term_;
  double offset_ = 0;            // RawGradient's J at the reference state
  double potential_offset_ = 0;  // ChainPotential there
};

// The largest term's tangent size: r_N, q_N, a joint's coordinates, r_1, q_1.
inline constexpr int kMaxTermTangent = 12 + kMaxJointTangent;

// Term-level kernels, exposed for tests and benchmarks: the tangent gradient g (local tangent
// coordinates of the term's blocks, in the order of Term::blocks) and Hessian H (row-major,
// local size K x K, exactly symmetric: TangentModel's scatter reads a row for a column) of
// term t at x. Returns the term's potential.
int TermTangentSize(const Problem& problem, const Term& term);
double TermGradient(const Problem& problem, const Term& term, const VecX& x, double* g);
double TermHessian(const Problem& problem, const Term& term, const VecX& x, double* g, double* H);
// The same Hessian by one level of forward differentiation of the term's whole gradient (the
// test oracle of the closed forms and of the chained first elements).
double TermHessianAD(const Problem& problem, const Term& term, const VecX& x, double* g, double* H);

}  // namespace jb
