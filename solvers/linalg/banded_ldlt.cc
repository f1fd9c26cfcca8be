// SPDX-License-Identifier: MIT
#include "solvers/linalg/banded_ldlt.h"

#include <algorithm>
#include <cmath>

namespace jb {

int BandedLdlt::HalfBandwidth(PatternView lower) {
  int b = 0;
  for (int j = 0; j < lower.n; ++j)
    for (int k = lower.outer[j]; k < lower.outer[j + 1]; ++k) b = std::max(b, lower.inner[k] - j);
  return b;
}

void BandedLdlt::Analyze(PatternView lower) {
  n_ = lower.n;
  b_ = std::max(1, HalfBandwidth(lower));
  band_.assign(static_cast<size_t>(n_) * b_, 0.0);
  d_.assign(n_, 0.0);
  work_.assign(b_, 0.0);
}

void BandedLdlt::Clear() {
  std::fill(band_.begin(), band_.end(), 0.0);
  std::fill(d_.begin(), d_.end(), 0.0);
}

bool BandedLdlt::Factorize(const SparseMatrix& lower) {
  Clear();
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  const double* values = lower.valuePtr();
  for (int j = 0; j < n_; ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k)
      if (inner[k] >= j) Set(inner[k], j, values[k]);
  return FactorizeInPlace();
}

bool BandedLdlt::FactorizeInPlace() {
  // Right-looking: column j, scaled by 1/d_j, updates columns j+1 .. j+b.
  double* w = work_.data();
  for (int j = 0; j < n_; ++j) {
    const double dj = d_[j];
    if (dj == 0 || !std::isfinite(dj)) return false;
    double* col = band_.data() + static_cast<size_t>(j) * b_;
    const int m = std::min(b_, n_ - 1 - j);
    for (int r = 0; r < m; ++r) {
      w[r] = col[r];       // d_j L(j+1+r, j)
      col[r] = w[r] / dj;  // L(j+1+r, j)
    }
    for (int c = 0; c < m; ++c) {  // column j+1+c: rows j+1+c .. j+m
      const double f = col[c];
      d_[j + 1 + c] -= f * w[c];
      double* target = band_.data() + static_cast<size_t>(j + 1 + c) * b_;
      for (int r = c + 1; r < m; ++r) target[r - c - 1] -= col[r] * w[c];
    }
  }
  return true;
}

void BandedLdlt::Solve(double* x) const {
  for (int j = 0; j < n_; ++j) {  // L y = b
    const double* col = band_.data() + static_cast<size_t>(j) * b_;
    const int m = std::min(b_, n_ - 1 - j);
    for (int r = 0; r < m; ++r) x[j + 1 + r] -= col[r] * x[j];
  }
  for (int j = 0; j < n_; ++j) x[j] /= d_[j];  // D z = y
  for (int j = n_ - 1; j >= 0; --j) {          // L^T x = z
    const double* col = band_.data() + static_cast<size_t>(j) * b_;
    const int m = std::min(b_, n_ - 1 - j);
    double s = x[j];
    for (int r = 0; r < m; ++r) s -= col[r] * x[j + 1 + r];
    x[j] = s;
  }
}

}  // namespace jb
