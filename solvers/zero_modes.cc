// SPDX-License-Identifier: MIT
#include "solvers/zero_modes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace jb {

double ZeroTolerance(const SparseMatrix& H, const VecX& scale) {
  double dmax = 0;
  for (int j = 0; j < H.outerSize(); ++j)  // lower triangle, sorted: (j, j) first
    if (H.outerIndexPtr()[j] < H.outerIndexPtr()[j + 1] &&
        H.innerIndexPtr()[H.outerIndexPtr()[j]] == j)
      dmax = std::max(dmax, std::abs(H.valuePtr()[H.outerIndexPtr()[j]]) * scale[j] * scale[j]);
  return 1e3 * std::numeric_limits<double>::epsilon() * dmax;
}

namespace {

Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& W) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(W);
  return qr.householderQ() * Eigen::MatrixXd::Identity(W.rows(), W.cols());
}

void SolveColumns(const StiffnessFactor& f, const Eigen::MatrixXd& V, Eigen::MatrixXd* W) {
  W->resize(V.rows(), V.cols());
  for (int j = 0; j < V.cols(); ++j) W->col(j) = f.SolveScaledRaw(V.col(j));
}

}  // namespace

ZeroModes FindZeroModes(const StiffnessFactor& f, double tol) {
  ZeroModes z;
  const int k = f.negative_pivots();
  const int n = static_cast<int>(f.scale().size());
  if (!f.ok() || f.zero_pivots() > 0 || k > kMaxZeroModes || n == 0) return z;
  const int m = std::min(k + 1, n);
  Eigen::MatrixXd V(n, m), W;
  for (int i = 0; i < n; ++i)  // fixed, generic start
    for (int j = 0; j < m; ++j) V(i, j) = std::sin(1.0 + 7.0 * i + 3.0 * j);
  SolveColumns(f, V, &W);  // the held coordinates become 0
  Eigen::VectorXd mu(m);
  Eigen::MatrixXd ritz;
  for (int it = 0; it < 4; ++it) {
    V = Orthonormal(W);
    SolveColumns(f, V, &W);
    Eigen::MatrixXd T = V.transpose() * W;  // V^T H_hat^-1 V
    T = 0.5 * (T + T.transpose()).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T);
    for (int j = 0; j < m; ++j) {
      const double theta = es.eigenvalues()[j];
      mu[j] = theta != 0 ? 1.0 / theta : std::numeric_limits<double>::infinity();
    }
    ritz = V * es.eigenvectors();
    // A state far from a zero (a saddle: a compressed straight column) is told at once.
    if (mu.cwiseAbs().minCoeff() > 1e6 * tol) return z;
  }
  std::vector<int> zeros;
  for (int j = 0; j < m; ++j)
    if (std::abs(mu[j]) <= tol) zeros.push_back(j);
  z.count = static_cast<int>(zeros.size());
  z.modes.resize(n, z.count);
  z.values.resize(z.count);
  for (int c = 0; c < z.count; ++c) {
    z.modes.col(c) = ritz.col(zeros[c]);
    z.values[c] = mu[zeros[c]];
    if (mu[zeros[c]] < 0) ++z.negative;
  }
  if (z.count > 1) z.modes = Orthonormal(z.modes);
  return z;
}

void ProjectedSolve(const StiffnessFactor& f, const ZeroModes& z, const VecX& rhs, VecX* out) {
  VecX b = f.scale().cwiseProduct(rhs);
  if (z.count) b -= z.modes * (z.modes.transpose() * b);
  *out = f.SolveScaledRaw(b);
  if (z.count) *out -= z.modes * (z.modes.transpose() * *out);
}

}  // namespace jb
