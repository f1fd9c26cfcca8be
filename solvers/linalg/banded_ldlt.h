// SPDX-License-Identifier: MIT
// LDL^T of a symmetric banded matrix without pivoting, in place, allocation-free after
// Analyze: the factorisation of the tangent stiffness (solvers/linalg/stiffness_factor.h) in the
// chain order, where the pattern of models/tangent_model.h is banded (half bandwidth 12 for a
// chain of beams: two nodes of six coordinates per element). Same arithmetic as a sparse
// LDL^T in the natural order (no fill outside the band, no pivoting), so the same inertia
// (Sylvester: the signs of D); n b^2 flops, on contiguous columns.
#pragma once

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
  // The same in two steps, without a matrix: Clear, Set every entry (i >= j, inside the band),
  // then FactorizeInPlace.
  void Clear();
  void Set(int i, int j, double value) {
    if (i == j)
      d_[j] = value;
    else
      band_[static_cast<size_t>(j) * b_ + (i - j - 1)] = value;
  }
  bool FactorizeInPlace();
  const std::vector<double>& D() const { return d_; }
  // x = A^-1 b in place (x may be b).
  void Solve(double* x) const;
  int bandwidth() const { return b_; }

 private:
  int n_ = 0, b_ = 0;
  // Column j holds L(j+1 .. j+b, j) at band_[j * b_ + (i - j - 1)] (zero past the end).
  std::vector<double> band_, d_, work_;
};

}  // namespace jb
