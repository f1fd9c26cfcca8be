// SPDX-License-Identifier: MIT
// LDL^T of a symmetric banded matrix without pivoting, in place, allocation-free after
// Analyze: the factorisation of the tangent stiffness (solvers/linalg/stiffness_factor.h) in the
// chain order, where the pattern of models/tangent_model.h is banded (half bandwidth 12 for a
// chain of beams: two nodes of six coordinates per element). A sparse LDL^T in the natural
// order has no fill outside the band either, and without pivoting the same inertia (Sylvester:
// the signs of D); n b^2 flops, on contiguous columns. With AVX2 and FMA, bands of 4 to 24 run
// vectorised kernels (banded_ldlt.cc): the factor is the generic loops' operations in their
// order, each update one fused multiply-add (bit for bit the generic code's where the compiler
// contracts its a - b * c into an FMA, as the Release build does), and the back substitution
// sums in another order (a few ulps).
#pragma once

#include <algorithm>
#include <vector>

#include "models/tangent_model.h"

namespace jb {

class BandedLdlt {
 public:
  // The half bandwidth b = max(i - j) over the pattern (lower triangle, compressed columns).
  static int HalfBandwidth(PatternView lower);
  void Analyze(PatternView lower);
  // Factors the matrix with the pattern of Analyze and these values. False at a zero or
  // non-finite pivot.
  bool Factorize(const SparseMatrix& lower);
  // The same in two steps, without a matrix: Fill, then FactorizeInPlace. Fill writes the band
  // from `lower` (the pattern of Analyze, lower triangle), entry (i, j) stored at index k of its
  // values as off(k, i, j) and (j, j) as diagonal(k, j) (upper entries skipped), column by
  // column, each band column
  // cleared just before it is written (one pass over the band); std::invalid_argument for an
  // entry outside the band.
  template <typename Off, typename Diagonal>
  void Fill(PatternView lower, Off&& off, Diagonal&& diagonal);
  // Fill with off(k, i, j) = s_i v_k s_j and diagonal(k, j) = s_j v_k s_j + shift w_j (the
  // factorisation's common case, solvers/linalg/stiffness_factor.h), v the values of `lower`:
  // the same values. A chain's column (its diagonal, then consecutive rows) is one pass that
  // writes each band entry once; any other column goes through Fill's path.
  void FillScaled(PatternView lower, const double* v, const double* s, double shift,
                  const double* w);
  bool FactorizeInPlace();
  const std::vector<double>& D() const { return d_; }
  // x = A^-1 b in place (x may be b).
  void Solve(double* x) const;
  int bandwidth() const { return b_; }

 private:
  void ThrowOutsideTheBand() const;

  int n_ = 0, b_ = 0;
  // Column j holds L(j+1 .. j+b, j) at band_[j * b_ + (i - j - 1)] (zero past the end).
  std::vector<double> band_, d_, work_;
};

template <typename Off, typename Diagonal>
void BandedLdlt::Fill(PatternView lower, Off&& off, Diagonal&& diagonal) {
  if (lower.n != n_) ThrowOutsideTheBand();
  for (int j = 0; j < n_; ++j) {
    double* col = band_.data() + static_cast<size_t>(j) * b_;
    std::fill(col, col + b_, 0.0);
    d_[j] = 0;
    int k = lower.outer[j];
    const int end = lower.outer[j + 1];
    while (k < end && lower.inner[k] < j) ++k;
    if (k < end && lower.inner[k] == j) d_[j] = diagonal(k++, j);
    if (k == end) continue;
    const int first = lower.inner[k], m = end - k;
    if (first == j + 1 && lower.inner[end - 1] == j + m && m <= b_) {
      // Rows j+1 .. j+m (a chain's column): a contiguous run, which the compiler vectorises.
      for (int r = 0; r < m; ++r) col[r] = off(k + r, j + 1 + r, j);
      continue;
    }
    for (; k < end; ++k) {
      const int i = lower.inner[k];
      if (i < j) continue;  // an upper entry (rows not sorted): not the lower triangle's
      if (i == j)
        d_[j] = diagonal(k, j);
      else if (i - j <= b_)
        col[i - j - 1] = off(k, i, j);
      else
        ThrowOutsideTheBand();
    }
  }
}

}  // namespace jb
