// SPDX-License-Identifier: MIT
#include "solvers/linalg/zero_modes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace jb {

double ZeroTolerance(const SparseMatrix& H, const VecX& scale) {
  double dmax = 0;
  for (int j = 0; j < H.outerSize(); ++j)  // lower triangle, sorted: (j, j) first
    if (H.outerIndexPtr()[j] < H.outerIndexPtr()[j + 1] &&
        H.innerIndexPtr()[H.outerIndexPtr()[j]] == j)
      dmax = std::max(dmax, std::abs(H.valuePtr()[H.outerIndexPtr()[j]]) * scale[j] * scale[j]);
  const double n = std::max<double>(1, H.outerSize());
  return 64 * std::numeric_limits<double>::epsilon() * dmax / std::sqrt(n);
}

double FamilyTolerance(const SparseMatrix& H, const VecX& scale, const VecX& g,
                       const std::vector<int>& held) {
  double sum = g.cwiseProduct(scale).squaredNorm();
  for (int i : held) sum -= (g[i] * scale[i]) * (g[i] * scale[i]);
  return ZeroTolerance(H, scale) + std::sqrt(std::max(sum, 0.0));
}

namespace {

// At most kMaxZeroModes + 1 columns: the small matrices live on the stack.
using Small =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxZeroModes + 1, kMaxZeroModes + 1>;

// Modified Gram-Schmidt, twice (orthonormal to rounding for these few columns), in place.
void Orthonormalize(Eigen::MatrixXd* V) {
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < V->cols(); ++j) {
      for (int i = 0; i < j; ++i) V->col(j) -= V->col(i).dot(V->col(j)) * V->col(i);
      const double n = V->col(j).norm();
      if (n > 0) V->col(j) /= n;
    }
}

void SolveColumns(const StiffnessFactor& f, const Eigen::MatrixXd& V, Eigen::MatrixXd* W,
                  VecX* work) {
  for (int j = 0; j < V.cols(); ++j) {
    *work = V.col(j);
    f.SolveScaledRaw(*work, work);  // in place; held coordinates become 0
    W->col(j) = *work;
  }
}

}  // namespace

const ZeroModes& ZeroModeFinder::Find(const StiffnessFactor& f, double tol) {
  z_.count = z_.negative = 0;
  const int k = f.negative_pivots();
  const int n = static_cast<int>(f.scale().size());
  if (!f.ok() || f.zero_pivots() > 0 || k > kMaxZeroModes || n == 0) return z_;
  const int m = std::min(k + 1, n);
  V_.resize(n, m);
  W_.resize(n, m);
  for (int i = 0; i < n; ++i)  // fixed, generic start
    for (int j = 0; j < m; ++j) V_(i, j) = std::sin(1.0 + 7.0 * i + 3.0 * j);
  SolveColumns(f, V_, &W_, &b_);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxZeroModes + 1, 1> mu(m);
  Small Y;
  for (int it = 0; it < 4; ++it) {
    V_ = W_;
    Orthonormalize(&V_);
    SolveColumns(f, V_, &W_, &b_);
    Small T = V_.transpose() * W_;  // V^T H_hat^-1 V
    T = (0.5 * (T + T.transpose())).eval();
    const Eigen::SelfAdjointEigenSolver<Small> es(T);
    for (int j = 0; j < m; ++j) {
      const double theta = es.eigenvalues()[j];
      mu[j] = theta != 0 ? 1.0 / theta : std::numeric_limits<double>::infinity();
    }
    Y = es.eigenvectors();
    // A state far from a zero (a saddle: a compressed straight column) is told at once.
    if (mu.cwiseAbs().minCoeff() > 1e6 * tol) return z_;
  }
  int zeros[kMaxZeroModes + 1];
  for (int j = 0; j < m; ++j)
    if (std::abs(mu[j]) <= tol) zeros[z_.count++] = j;
  if (z_.count == 0) return z_;
  z_.modes.resize(n, z_.count);
  z_.values.resize(z_.count);
  for (int c = 0; c < z_.count; ++c) {
    z_.modes.col(c) = V_ * Y.col(zeros[c]);  // the Ritz vector
    z_.values[c] = mu[zeros[c]];
    if (mu[zeros[c]] < 0) ++z_.negative;
  }
  Orthonormalize(&z_.modes);
  return z_;
}

void ZeroModeFinder::ProjectedSolve(const StiffnessFactor& f, const VecX& rhs, VecX* out) {
  b_ = f.scale().cwiseProduct(rhs);
  for (int c = 0; c < z_.count; ++c) b_ -= z_.modes.col(c).dot(b_) * z_.modes.col(c);
  f.SolveScaledRaw(b_, out);
  for (int c = 0; c < z_.count; ++c) *out -= z_.modes.col(c).dot(*out) * z_.modes.col(c);
}

bool IsRigidTurn(const Problem& problem, const VecX& x, const VecX& t) {
  // Least squares for (a, b) in dr_n = a x r_n + b = -[r_n]x a + b: 6 normal equations.
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  double size = 0;
  int nodes = 0;
  for (const Block& b : problem.blocks()) {
    if (b.kind != BlockKind::kPosition) continue;
    const Vec3 r = x.segment<3>(b.offset), dr = t.segment<3>(b.tangent_offset);
    Eigen::Matrix<double, 3, 6> J;
    J << 0, r.z(), -r.y(), 1, 0, 0,  //
        -r.z(), 0, r.x(), 0, 1, 0,   //
        r.y(), -r.x(), 0, 0, 0, 1;   // -[r]x, I
    A += J.transpose() * J;
    rhs += J.transpose() * dr;
    size = std::max(size, dr.norm());
    ++nodes;
  }
  if (nodes < 3 || !(size > 0)) return false;
  const Eigen::Matrix<double, 6, 1> ab = A.ldlt().solve(rhs);
  double misfit = 0;
  for (const Block& b : problem.blocks()) {
    if (b.kind != BlockKind::kPosition) continue;
    const Vec3 r = x.segment<3>(b.offset), dr = t.segment<3>(b.tangent_offset);
    misfit = std::max(misfit, (dr - (ab.head<3>().cross(r) + ab.tail<3>())).norm());
  }
  return misfit <= 1e-6 * size;
}

void KeepRigidTurns(const Problem& problem, const VecX& x, const StiffnessFactor& f, ZeroModes* z) {
  int kept = 0, negative = 0;
  for (int c = 0; c < z->count; ++c) {
    if (!IsRigidTurn(problem, x, f.ToTangent(z->modes.col(c)))) continue;
    z->modes.col(kept) = z->modes.col(c);
    z->values[kept] = z->values[c];
    negative += z->values[c] < 0;
    ++kept;
  }
  z->count = kept;
  z->negative = negative;
  z->modes.conservativeResize(Eigen::NoChange, kept);
  z->values.conservativeResize(kept);
}

const ZeroModes& ZeroModeFinder::KeepRigidTurns(const Problem& problem, const VecX& x,
                                                const StiffnessFactor& f) {
  if (z_.count > 0) jb::KeepRigidTurns(problem, x, f, &z_);
  return z_;
}

ZeroModes FindZeroModes(const StiffnessFactor& f, double tol) {
  ZeroModeFinder finder;
  return finder.Find(f, tol);
}

}  // namespace jb
