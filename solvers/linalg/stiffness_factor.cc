// SPDX-License-Identifier: MIT
#include "solvers/linalg/stiffness_factor.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "solvers/linalg/scaling.h"

namespace jb {

namespace {
// FNV-1a over the row indices: the band factor keeps the pattern's column pointers and this,
// not a copy of its rows, to check that a metric lies on the same pattern.
uint64_t RowHash(PatternView m) {
  uint64_t h = 1469598103934665603ull;
  for (int k = 0; k < m.nonZeros(); ++k) {
    h ^= static_cast<uint32_t>(m.inner[k]);
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace

StiffnessFactor::StiffnessFactor(const Problem& problem, PatternView pattern)
    : scale_(TangentScale(problem)),
      weights_(VecX::Ones(pattern.n)),
      outer_(pattern.outer, pattern.outer + pattern.n + 1),
      row_hash_(RowHash(pattern)),
      held_(pattern.n, 0) {
  // The symbolic analysis, from the pattern itself: the band factor needs no copy of the
  // matrix (a copy made here and dropped at the first factorisation was the peak of a solve,
  // 68 MB at 6e5 unknowns); the sparse one factors a copy of it.
  use_banded_ = BandedLdlt::HalfBandwidth(pattern) <= kMaxBand;
  if (use_banded_) {
    banded_.Analyze(pattern);
  } else {
    work_ = ZeroMatrixOn(pattern);
    ldlt_.analyzePattern(work_);
  }
}

void StiffnessFactor::set_shift_metric(const SparseMatrix& M) {
  const bool same =
      M.rows() + 1 == static_cast<int>(outer_.size()) &&
      std::equal(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1, outer_.begin()) &&
      RowHash(M) == row_hash_;
  if (!same)
    throw std::invalid_argument("StiffnessFactor: the metric is not on the tangent pattern");
  metric_.resize(M.nonZeros());
  for (int j = 0; j < M.outerSize(); ++j)
    for (int k = M.outerIndexPtr()[j]; k < M.outerIndexPtr()[j + 1]; ++k)
      metric_[k] = scale_[M.innerIndexPtr()[k]] * M.valuePtr()[k] * scale_[j];
}

bool StiffnessFactor::Factorize(const SparseMatrix& H, const std::vector<int>& held, double shift) {
  std::fill(held_.begin(), held_.end(), 0);
  for (int i : held) held_[i] = 1;
  // The metric's values and the sparse factor's matrix are indexed like the pattern's entries.
  if ((metric_.size() || !use_banded_) &&
      (H.rows() + 1 != static_cast<int>(outer_.size()) ||
       !std::equal(H.outerIndexPtr(), H.outerIndexPtr() + H.outerSize() + 1, outer_.begin())))
    throw std::invalid_argument("StiffnessFactor::Factorize: H is not on the pattern");
  // The kept matrix (band factor): H's pattern, taken on first use.
  if (use_banded_ && keep_matrix_ && work_.nonZeros() != H.nonZeros()) work_ = H;
  negative_ = zero_ = 0;
  if (use_banded_ && !keep_matrix_) {
    // S H S + shift (weights or metric), held rows and columns as identity, into the band.
    const double* in = H.valuePtr();
    const double* s = scale_.data();
    const double* w = weights_.data();
    if (metric_.size() == 0 && held.empty()) {  // the common case: no branch per entry
      banded_.FillScaled(H, in, s, shift, w);
    } else {
      const char* hd = held_.data();
      const double* metric = metric_.data();
      const bool has_metric = metric_.size() > 0;
      auto value = [&](int k, int i, int j) {
        if (hd[i] || hd[j]) return i == j ? 1.0 : 0.0;
        double v = s[i] * in[k] * s[j];
        if (has_metric) v += shift * metric[k];
        if (i == j && !has_metric) v += shift * w[j];
        return v;
      };
      banded_.Fill(H, value, [&](int k, int j) { return value(k, j, j); });
    }
    ok_ = banded_.FactorizeInPlace();
    if (!ok_) return false;
    // FactorizeInPlace refuses a zero or non-finite pivot: zero_ stays 0. Without a branch.
    for (double d : banded_.D()) negative_ += d < 0;
    return true;
  }
  const int* outer = H.outerIndexPtr();
  const int* inner = H.innerIndexPtr();
  const double* in = H.valuePtr();
  double* out = work_.valuePtr();
  for (int j = 0; j < H.outerSize(); ++j) {
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      out[k] = (held_[i] || held_[j]) ? 0.0 : scale_[i] * in[k] * scale_[j];
      if (metric_.size() && !(held_[i] || held_[j])) out[k] += shift * metric_[k];
    }
    const int d = outer[j];  // lower triangle, sorted: (j, j) first
    if (metric_.size())
      out[d] = held_[j] ? 1.0 : out[d];
    else
      out[d] = held_[j] ? 1.0 : out[d] + shift * weights_[j];
  }
  if (use_banded_) {
    ok_ = banded_.Factorize(work_);
    if (!ok_) return false;
    // FactorizeInPlace refuses a zero or non-finite pivot: zero_ stays 0. Without a branch.
    for (double d : banded_.D()) negative_ += d < 0;
    return true;
  }
  ldlt_.factorize(work_);
  ok_ = ldlt_.info() == Eigen::Success;
  if (!ok_) return false;
  const VecX& D = ldlt_.vectorD();
  for (int i = 0; i < D.size(); ++i) {
    if (D[i] < 0) ++negative_;
    if (D[i] == 0 || !std::isfinite(D[i])) ++zero_;
  }
  return true;
}

const SparseMatrix& StiffnessFactor::matrix() const {
  if (use_banded_ && !keep_matrix_)
    throw std::logic_error("StiffnessFactor::matrix: set_keep_matrix(true) before Factorize");
  return work_;
}

void StiffnessFactor::SolveScaled(const VecX& rhs, VecX* out) const {
  out->resize(rhs.size());
  for (int i = 0; i < rhs.size(); ++i) (*out)[i] = held_[i] ? 0.0 : scale_[i] * rhs[i];
  if (use_banded_)
    banded_.Solve(out->data());
  else
    *out = ldlt_.solve(*out);
  for (int i = 0; i < out->size(); ++i)
    if (held_[i]) (*out)[i] = 0;
}

VecX StiffnessFactor::SolveScaled(const VecX& rhs) const {
  return SolveScaledRaw(scale_.cwiseProduct(rhs));
}

void StiffnessFactor::SolveScaledRaw(const VecX& b, VecX* out) const {
  if (out != &b) *out = b;
  for (int i = 0; i < out->size(); ++i)
    if (held_[i]) (*out)[i] = 0;
  if (use_banded_)
    banded_.Solve(out->data());
  else
    *out = ldlt_.solve(*out).eval();
  for (int i = 0; i < out->size(); ++i)
    if (held_[i]) (*out)[i] = 0;
}

VecX StiffnessFactor::SolveScaledRaw(const VecX& rhs) const {
  VecX b = rhs;
  for (int i = 0; i < b.size(); ++i)
    if (held_[i]) b[i] = 0;
  VecX y = b;
  if (use_banded_)
    banded_.Solve(y.data());
  else
    y = ldlt_.solve(b);
  for (int i = 0; i < y.size(); ++i)
    if (held_[i]) y[i] = 0;
  return y;
}

}  // namespace jb
