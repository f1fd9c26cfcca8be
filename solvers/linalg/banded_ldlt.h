// SPDX-License-Identifier: MIT
// LDL^T of a symmetric banded matrix without pivoting, in place, allocation-free after
// Analyze: the factorisation of the tangent stiffness (solvers/linalg/stiffness_factor.h) in the
// chain order, where the pattern of models/tangent_model.h is banded (half bandwidth 11 for a
// chain of beams: two nodes of six coordinates per element; stored as 12, StoredBand).
// Entries past Analyze's half bandwidth are refused (std::invalid_argument), whatever the
// stored band. A sparse LDL^T in the natural order has no fill outside the band either, and without
// pivoting the same inertia (Sylvester: the signs of D); n b^2 flops, on contiguous columns. With
// AVX2 and FMA, bands of 4 to 24 run vectorised kernels (banded_ldlt.cc): the factor is the generic
// loops' operations in their order, each update one fused multiply-add (bit for bit the generic
// code's where the compiler contracts its a - b * c into an FMA, as the Release build does), and
// the back substitution sums in another order (a few ulps).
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
  // from `lower` (the pattern of Analyze, lower triangle, each column's rows in increasing
  // order, as a compressed Eigen matrix has them), entry (i, j) stored at index k of its values
  // as off(k, i, j) and (j, j) as diagonal(k, j) (upper entries skipped), column by column, in
  // one pass over the band; std::invalid_argument for an entry outside the band. A chain's
  // column (its diagonal, then consecutive rows: every column of a chain of beams) writes each
  // band entry once, the rows as one contiguous run and zeros past it; any other column is
  // cleared, then written entry by entry. off and diagonal read the caller's values, never
  // the band.
  template <typename Off, typename Diagonal>
  void Fill(PatternView lower, Off&& off, Diagonal&& diagonal);
  // Fill with off(k, i, j) = s_i v_k s_j and diagonal(k, j) = s_j v_k s_j + shift w_j, v the
  // values of `lower`: the stiffness factor's common case, the same values. With AVX2 a chain's
  // column is written as whole vectors (masked loads of its run, zeros past it: no loop of
  // variable length); every other column as Fill writes it.
  void FillScaled(PatternView lower, const double* v, const double* s, double shift,
                  const double* w);
  bool FactorizeInPlace();
  const std::vector<double>& D() const { return d_; }
  // x = A^-1 b in place (x may be b).
  void Solve(double* x) const;
  // The half bandwidth of Analyze's pattern.
  int bandwidth() const { return pattern_b_; }
  // The half bandwidth the band is stored with for a pattern's b: b, or with AVX2 and FMA b + 1
  // for a band of 3 mod 4 from 7 to 23 (a zero row: columns of whole aligned vectors,
  // banded_ldlt.cc).
  static int StoredBand(int b);

 private:
  void ThrowOutsideTheBand() const;
  // Column j of Fill.
  template <typename Off, typename Diagonal>
  void FillColumn(PatternView lower, int j, Off&& off, Diagonal&& diagonal);
  // m if column j of `lower` is a chain's, (j, j) then rows j+1 .. j+m inside the analysed
  // band (models/sparsity_pattern.h ColumnSlots: one run from the diagonal); else -1.
  int ChainRun(PatternView lower, int j) const {
    const ColumnSlots slot(lower, j);
    const int m = slot.end - slot.begin - 1;
    return slot.consecutive && slot.first == j && m <= pattern_b_ ? m : -1;
  }

  int n_ = 0, pattern_b_ = 0, b_ = 0;  // b_ = StoredBand(pattern_b_)
  // Column j holds L(j+1 .. j+b_, j) at band_[j * b_ + (i - j - 1)] (zero past the pattern's
  // band); 32-byte aligned, as the vectorised kernels' columns.
  std::vector<double, Eigen::aligned_allocator<double>> band_;
  std::vector<double> d_, work_;
};

template <typename Off, typename Diagonal>
void BandedLdlt::Fill(PatternView lower, Off&& off, Diagonal&& diagonal) {
  if (lower.n != n_) ThrowOutsideTheBand();
  for (int j = 0; j < n_; ++j) FillColumn(lower, j, off, diagonal);
}

template <typename Off, typename Diagonal>
void BandedLdlt::FillColumn(PatternView lower, int j, Off&& off, Diagonal&& diagonal) {
  double* col = band_.data() + static_cast<size_t>(j) * b_;
  const int begin = lower.outer[j], end = lower.outer[j + 1], m = ChainRun(lower, j);
  if (m >= 0) {
    // (j, j), then rows j+1 .. j+m (sorted, hence all of them): a run the compiler vectorises.
    d_[j] = diagonal(begin, j);
    // ivdep: off reads no band entry (the contract); without it the vectorised loop tests
    // the overlap of the band and off's operands in every column.
#pragma GCC ivdep
    for (int r = 0; r < m; ++r) col[r] = off(begin + 1 + r, j + 1 + r, j);
    for (int r = m; r < b_; ++r) col[r] = 0;
    return;
  }
  std::fill(col, col + b_, 0.0);
  d_[j] = 0;
  for (int k = begin; k < end; ++k) {
    const int i = lower.inner[k];
    if (i < j) continue;  // an upper entry: not the lower triangle's
    if (i == j)
      d_[j] = diagonal(k, j);
    else if (i - j <= pattern_b_)
      col[i - j - 1] = off(k, i, j);
    else
      ThrowOutsideTheBand();
  }
}

}  // namespace jb
