// SPDX-License-Identifier: MIT
// Rounding-zero eigenvalues of a factored reduced tangent: the neutral modes of a continuous
// symmetry. A column of isotropic section (EI_1 = EI_2) buckled beyond P_cr may turn its plane
// about the load axis at no cost; every turned shape is an equilibrium of the same energy, and
// the tangent has an exact zero eigenvalue, which rounding makes +-1e-19 ... 1e-16 of its
// largest diagonal entry. Counted as a negative pivot, it would make the inertia call the
// state unstable and leave the Newton step undefined along the mode. The measurements behind
// the thresholds are in docs/performance.md.
//
// ZeroModeFinder::Find(f, tol): f holds the LDL^T of H_hat (solvers/linalg/stiffness_factor.h)
// with k negative pivots, 0 <= k <= kMaxZeroModes (a rounding zero may come out positive).
// Block inverse iteration with k + 1 vectors and a Rayleigh-Ritz step on H_hat^-1 gives the
// k + 1 eigenvalues of H_hat nearest 0. The modes returned are those with |mu| <= tol
// (orthonormal in the dimensionless coordinates, 0 on the held coordinates); `negative` counts
// the negative ones among them, so the inertia without the zeros is k - negative negative
// eigenvalues. Nothing is found (count 0) when k is out of range or the factorisation failed.
// Cost: 2 (k + 1) solves when no eigenvalue is within 1e6 tol of 0, 8 (k + 1) otherwise.
//
// ZeroTolerance(H, scale) = 64 eps max_j H_hat_jj / sqrt(n): the rounding of the Rayleigh
// quotient of a smooth mode, whose entries' errors (relative eps) add up like a random sum.
// Bending eigenvalues of the slenderest chains (EA L^2/EI = 1e10) stay orders of magnitude
// above it (tests/solvers/linalg/zero_modes_test.cc holds both sides).
//
// KeepRigidTurns(problem, x, f): a magnitude alone cannot tell a symmetry under extreme
// conditioning, so a zero mode is kept only if its position part is a rigid turn,
// dr_n = a x r_n + b at every free node to 1e-6 (least squares in a and b): the tangent of a
// family of equilibria obtained by turning the deformed chain about a fixed axis (the only
// continuous symmetries of a chain under dead loads). A physical mode near a bifurcation bends
// the chain and is not one.
//
// ProjectedSolve: xi_hat = P H_hat^-1 P S rhs, P = I - V V^T (V the zero modes): the Newton
// correction on the complement of the zero modes, the minimum-norm one along a family of
// equilibria.
#pragma once

#include "solvers/linalg/stiffness_factor.h"

namespace jb {

inline constexpr int kMaxZeroModes = 3;

struct ZeroModes {
  int count = 0;          // eigenvalues with |mu| <= tol among the k + 1 nearest 0
  int negative = 0;       // of which negative
  Eigen::MatrixXd modes;  // n x count, orthonormal
  VecX values;            // their eigenvalues
};

double ZeroTolerance(const SparseMatrix& H, const VecX& scale);
// The tolerance for the neutral mode of a family at a state that is an equilibrium only to the
// solver's tolerance: ZeroTolerance + |S g|_2 (g the tangent gradient). Off the family by a
// correction delta the mode's curvature is of the size of the gradient, not of the rounding
// (measured on a buckled isotropic column converged to 3e-11: mu = -3e-12 to -1.7e-11 with
// |S g| = 5e-11 and ZeroTolerance 2.3e-12), and a tolerance of rounding alone would call such a
// converged state unstable. Only rigid turns pass KeepRigidTurns, so a mode that bends the
// chain is never taken for a zero by this larger magnitude (a chain on a joint support can
// turn rigidly about it: its pendulum mode, which is physical, then needs a curvature above
// this tolerance to be counted).
// `held`: the slides on their stops, whose components of g are the stops' reactions and are left
// out. No allocation (the measure calls it at every iteration).
double FamilyTolerance(const SparseMatrix& H, const VecX& scale, const VecX& g,
                       const std::vector<int>& held);

// The search with its workspace: no heap allocation per call once sized, unless modes are found
// (the convergence measure runs it at every call; bench/micro/allocation_benchmark.cc).
class ZeroModeFinder {
 public:
  // The modes of the factored f (header); valid until the next call.
  const ZeroModes& Find(const StiffnessFactor& f, double tol);
  // xi_hat = P H_hat^-1 P S rhs with the modes of the last Find on f (held coordinates 0);
  // *out may not alias rhs.
  void ProjectedSolve(const StiffnessFactor& f, const VecX& rhs, VecX* out);
  // Drops the modes of the last Find that are not rigid turns of x (header).
  const ZeroModes& KeepRigidTurns(const Problem& problem, const VecX& x, const StiffnessFactor& f);

 private:
  Eigen::MatrixXd V_, W_;
  VecX b_;
  ZeroModes z_;
};

// Whether the tangent vector's position part is a rigid turn of x, dr_n = a x r_n + b (header).
bool IsRigidTurn(const Problem& problem, const VecX& x, const VecX& mode_tangent);
void KeepRigidTurns(const Problem& problem, const VecX& x, const StiffnessFactor& f, ZeroModes* z);

// One-shot form of Find.
ZeroModes FindZeroModes(const StiffnessFactor& f, double tol);

// The factor's negative pivots that are not rounding zeros: negative_pivots() - z.negative.
inline int NegativeEigenvalues(const StiffnessFactor& f, const ZeroModes& z) {
  return f.negative_pivots() - z.negative;
}

}  // namespace jb
