// SPDX-License-Identifier: MIT
// Rounding-zero eigenvalues of a factored reduced tangent: the neutral modes of a continuous
// symmetry. A column of isotropic section (EI_1 = EI_2) buckled beyond P_cr may turn its plane
// about the load axis at no cost; every turned shape is an equilibrium of the same energy. The
// tangent has an exact zero eigenvalue there, computed as +-1e-19 ... 1e-16 of its largest
// diagonal entry (measured on the extremes suite's stop-*-push scenes at N = 64 and 2048). A
// negative one made the LDL^T inertia call the state unstable and left the Newton step
// undefined along the mode, so newton-rtr's trust region collapsed on it at N = 2048.
//
// FindZeroModes(f, tol): f holds the LDL^T of H_hat (solvers/stiffness_factor.h) with k
// negative pivots, 0 <= k <= kMaxZeroModes (a rounding zero may come out positive, and then
// the Newton correction along it is noise over noise). Block inverse iteration with k + 1 vectors and a
// Rayleigh-Ritz step on H_hat^-1 gives the k + 1 eigenvalues of H_hat nearest 0. The modes
// returned are those with |mu| <= tol (orthonormal in the dimensionless coordinates, 0 on the
// held coordinates); `negative` counts the negative ones among them, so the inertia without the
// zeros is k - negative negative eigenvalues. Nothing is found (count 0) when k is out of range
// or the factorisation failed. Cost: 2 (k + 1) solves when no eigenvalue is within 1e6 tol of
// 0 (the usual case), 8 (k + 1) otherwise; a solve is ~1/10 of a factorisation of the band.
//
// ZeroTolerance(H, scale) = 1e3 eps max_j H_hat_jj: the rank threshold of a rank-revealing
// factorisation. An eigenvalue of a matrix whose entries carry relative errors of a few eps
// cannot be told from 0 below eps |H_hat|; the factor 1e3 allows for the sums of terms in each
// entry. A physical eigenvalue is not called zero unless it is that close to 0: the bending
// eigenvalue EI/L of the chain above is 1e-8 of the largest diagonal entry at N = 2048 (5
// orders above the threshold), and a column called neutral by this test is within ~1e-5 of its
// critical load there, indistinguishable from it in double precision.
//
// ProjectedSolve: xi_hat = P H_hat^-1 P S rhs, P = I - V V^T (V the zero modes): the Newton
// correction on the complement of the zero modes, the minimum-norm one along a family of
// equilibria.
#pragma once

#include "solvers/stiffness_factor.h"

namespace jb {

inline constexpr int kMaxZeroModes = 3;

struct ZeroModes {
  int count = 0;     // eigenvalues with |mu| <= tol among the k + 1 nearest 0
  int negative = 0;  // of which negative
  Eigen::MatrixXd modes;  // n x count, orthonormal
  VecX values;            // their eigenvalues
};

double ZeroTolerance(const SparseMatrix& H, const VecX& scale);

ZeroModes FindZeroModes(const StiffnessFactor& f, double tol);

// xi_hat = P H_hat^-1 P S rhs (held coordinates 0); *out may not alias rhs.
void ProjectedSolve(const StiffnessFactor& f, const ZeroModes& z, const VecX& rhs, VecX* out);

// The factor's negative pivots that are not rounding zeros: negative_pivots() - z.negative.
inline int NegativeEigenvalues(const StiffnessFactor& f, const ZeroModes& z) {
  return f.negative_pivots() - z.negative;
}

}  // namespace jb
