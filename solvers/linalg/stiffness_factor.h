// SPDX-License-Identifier: MIT
// Sparse LDL^T of the tangent stiffness (models/tangent_model.h) in dimensionless coordinates,
// with its inertia: the linear algebra of newton-rtr, ceres-equilibrium, the convergence
// measure and buckling.
//
// Scaling. xi_hat = S^-1 xi with S = L (the chain length) for positions and slides and 1 for
// rotations and angles, so H_hat = S H S has the units of an energy in every entry and a
// dimensionless step is "positions / L, rotations in rad". Congruence keeps the inertia.
//
// Factorize(H, held, shift) factors H_hat + shift I with the coordinates in `held` (slides on
// an active stop) replaced by identity rows and columns: the reduced Hessian on the face of the
// tangent cone, padded so that the sparsity pattern, and hence the symbolic analysis, is fixed.
// In the natural (chain) order the matrix is banded, so there is no fill outside the band: a
// banded LDL^T (solvers/linalg/banded_ldlt.h: contiguous columns, no allocation after the first
// factorisation) when the half bandwidth is at most kMaxBand, Eigen's SimplicialLDLT in the
// natural order otherwise; the same arithmetic, so the same inertia. negative_pivots() counts the
// negative entries of D, the number of negative eigenvalues of the reduced matrix by Sylvester's
// law of inertia (held coordinates add positive pivots).
#pragma once

#include <Eigen/SparseCholesky>
#include <cstdint>
#include <vector>

#include "models/tangent_model.h"
#include "solvers/linalg/banded_ldlt.h"
#include "solvers/linalg/scaling.h"

namespace jb {

class StiffnessFactor {
 public:
  // The symbolic analysis of `pattern` (lower triangle), done here; the band factor keeps no
  // copy of it. Every H factored later has this pattern (the band factor accepts any lower
  // matrix inside the pattern's band without a metric; otherwise std::invalid_argument).
  StiffnessFactor(const Problem& problem, PatternView pattern);

  // False if the factorisation met an exact zero pivot (then nothing else is valid). The shift
  // is shift * W, W = diag(weights) (identity unless set), or shift * M_hat once a metric M is
  // set (M_hat = S M S, M in tangent coordinates on the pattern of the constructor: the same
  // column pointers and row indices, the rows compared by a hash; throws
  // std::invalid_argument otherwise).
  bool Factorize(const SparseMatrix& H, const std::vector<int>& held, double shift = 0);
  void set_shift_weights(const VecX& w) { weights_ = w; }
  void set_shift_metric(const SparseMatrix& M);
  bool ok() const { return ok_; }
  int negative_pivots() const { return negative_; }
  int zero_pivots() const { return zero_; }
  bool positive_definite() const { return ok_ && negative_ == 0 && zero_ == 0; }
  // The dimensionless solution xi_hat of H_hat xi_hat = S rhs (rhs a tangent gradient); held
  // coordinates get 0. The tangent step is S xi_hat (ToTangent).
  VecX SolveScaled(const VecX& rhs) const;
  // The same into *out (sized once, then no allocation); out may not alias rhs.
  void SolveScaled(const VecX& rhs, VecX* out) const;
  // H_hat^-1 b for b already in dimensionless coordinates (no S applied); held entries 0.
  VecX SolveScaledRaw(const VecX& b) const;
  // The same into *out (sized once, then no allocation with the band factor); out may alias b.
  void SolveScaledRaw(const VecX& b, VecX* out) const;
  static constexpr int kMaxBand = 64;
  VecX ToTangent(const VecX& xi_hat) const { return scale_.cwiseProduct(xi_hat); }
  VecX ToScaled(const VecX& xi) const { return xi.cwiseQuotient(scale_); }
  const VecX& scale() const { return scale_; }
  // The factored matrix H_hat (+ shift, held rows), lower triangle; only with
  // set_keep_matrix(true) before the first Factorize (buckling's inverse iteration). Otherwise,
  // with the band factor, the values go straight into the band and no copy of the matrix is
  // kept (68 MB at 6e5 unknowns).
  const SparseMatrix& matrix() const;
  void set_keep_matrix(bool keep) { keep_matrix_ = keep; }

 private:
  VecX scale_, weights_;
  VecX metric_;             // the values of M_hat on the pattern (empty: diagonal weights)
  SparseMatrix work_;       // the sparse factor's matrix, or the kept one; else empty
  std::vector<int> outer_;  // the pattern's column pointers (every H is checked against them)
  uint64_t row_hash_ = 0;   // a hash of its row indices (a metric is checked against it)
  std::vector<char> held_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
  BandedLdlt banded_;
  bool use_banded_ = false, keep_matrix_ = false;
  bool ok_ = false;
  int negative_ = 0, zero_ = 0;
};

}  // namespace jb
