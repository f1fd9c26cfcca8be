// SPDX-License-Identifier: MIT
// The banded LDL^T (solvers/linalg/banded_ldlt.h) against dense linear algebra: on random symmetric
// banded matrices, definite and indefinite, the solve has a residual at rounding and the signs
// of D count the eigenvalues of each sign (Sylvester's law of inertia, Eigen's
// SelfAdjointEigenSolver as the independent count), on every band from 4 to 24 (the vectorised
// kernels; the bands of 3 mod 4 stored with a zero row) and around their bounds; and on the
// tangent of a chain it is the factor StiffnessFactor uses.
#include "solvers/linalg/banded_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "solvers/linalg/stiffness_factor.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

SparseMatrix RandomBanded(int n, int b, double shift, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < n; ++j) {
    t.emplace_back(j, j, shift + u(gen));
    for (int i = j + 1; i <= std::min(n - 1, j + b); ++i) t.emplace_back(i, j, u(gen));
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// f, the factor of A (lower triangle), solves A x = rhs with a residual below tol relative, and
// its negative pivots count the negative eigenvalues of dense A.
void ExpectSolvesWithTheDenseInertia(const SparseMatrix& A, const BandedLdlt& f, double tol) {
  SCOPED_TRACE("n " + std::to_string(A.rows()) + " b " + std::to_string(f.bandwidth()));
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd L = Eigen::MatrixXd(A);
  Eigen::MatrixXd full = L + L.transpose();
  full.diagonal() = L.diagonal();
  VecX rhs = VecX::LinSpaced(n, -1, 2), x = rhs;
  f.Solve(x.data());
  EXPECT_LE((full * x - rhs).norm(), tol * (full.norm() * x.norm() + rhs.norm()));
  const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(full).eigenvalues();
  int negative_eigen = 0, negative_pivots = 0;
  for (int i = 0; i < n; ++i) negative_eigen += ev[i] < 0;
  for (double d : f.D()) negative_pivots += d < 0;
  EXPECT_EQ(negative_pivots, negative_eigen);
}

TEST(BandedLdlt, SolvesAndCountsTheInertiaOfDenseEigenvalues) {
  for (double shift : {8.0, 0.5, -8.0}) {
    for (int b : {1, 5, 12}) {
      const int n = 60;
      const SparseMatrix A = RandomBanded(n, b, shift, 3 + b);
      BandedLdlt f;
      f.Analyze(A);
      EXPECT_EQ(f.bandwidth(), b);
      ASSERT_TRUE(f.Factorize(A));
      ExpectSolvesWithTheDenseInertia(A, f, 1e-10);
    }
  }
}

// The same on bands of the vectorised kernels (4 .. 24, solvers/linalg/banded_ldlt.cc; 7, 11
// and 23 stored padded with a zero row, the others as they are) and past them, at sizes around each
// kernel's bounds (the generic head and tail, n < b): the residual at rounding, the inertia of the
// dense eigenvalues, and the factor the same as the generic arithmetic's on a band without its
// kernels (a band of 30 holding the same matrix: every entry past the real band zero, which the
// factorisation keeps zero).
TEST(BandedLdlt, EveryBandAndSizeAgainstDenseAndTheGenericKernel) {
  for (int b : {4, 5, 6, 7, 11, 12, 13, 16, 17, 23, 24, 30}) {
    for (int n : {1, 3, 5, 13, 17, 29, 30, 31, 57, 101, 203}) {
      for (double shift : {8.0, -8.0}) {
        const SparseMatrix A = RandomBanded(n, b, shift, 100 * b + n);
        BandedLdlt f;
        f.Analyze(A);
        ASSERT_TRUE(f.Factorize(A)) << "b " << b << " n " << n;
        ExpectSolvesWithTheDenseInertia(A, f, 1e-12);
        // The generic kernels: the same matrix in a band of 30 plus an entry of zero at the
        // band's edge (the pattern fixes the band).
        if (b >= 30 || n <= 30) continue;
        SparseMatrix wide = A;
        wide.coeffRef(30, 0) = 0.0;
        wide.makeCompressed();
        BandedLdlt generic;
        generic.Analyze(wide);
        ASSERT_EQ(generic.bandwidth(), 30);
        ASSERT_TRUE(generic.Factorize(wide));
        for (int i = 0; i < n; ++i)
          EXPECT_NEAR(f.D()[i], generic.D()[i], 1e-13 * std::abs(generic.D()[i]))
              << "b " << b << " n " << n << " i " << i;
      }
    }
  }
}

// A band of 11 is stored as 12 with AVX2 (a zero row): an entry at distance 12 is still past the
// band Analyze saw, and refused, by the chain path of Fill (a column's run of 12 rows) and by
// its per-entry path (a column with a hole) alike.
TEST(BandedLdlt, RefusesAnEntryPastTheAnalysedBandWhateverTheStoredBand) {
  const int n = 40, b = 11;
  const SparseMatrix A = RandomBanded(n, b, 8.0, 7);
  BandedLdlt f;
  f.Analyze(A);
  ASSERT_EQ(f.bandwidth(), b);
  ASSERT_TRUE(f.Factorize(A));
  for (const bool hole : {false, true}) {
    SparseMatrix wider = A;
    wider.coeffRef(18 + b + 1, 18) = 1e-3;  // column 18: rows 18 .. 30, a run of 12 below
    if (hole) wider.coeffRef(20, 18) = 0.0;
    if (hole) wider.prune([](int i, int j, double) { return !(i == 20 && j == 18); });
    wider.makeCompressed();
    EXPECT_THROW(f.Factorize(wider), std::invalid_argument) << "hole " << hole;
  }
}

// Fill with the stiffness factor's scaled, shifted values (S A S + shift W into the band), and
// FillScaled, against dense algebra, on patterns with holes inside the band, so that columns of
// both kinds occur: a chain's (its diagonal, then consecutive rows: the one-pass path, and
// FillScaled's whole vectors where the stored band is a multiple of 4: 8, and 11 stored as 12)
// and others (the per-entry path): the solve of the scaled, shifted matrix has a residual at
// rounding and its inertia is the dense one; FillScaled's factor is Fill's bit for bit.
TEST(BandedLdlt, FillIsTheScaledShiftedMatrixOnAnyPatternInTheBand) {
  for (int b : {6, 8, 11}) {
    SCOPED_TRACE("b " + std::to_string(b));
    const int n = 40;
    std::mt19937 gen(11 + b);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Eigen::Triplet<double, int>> t;
    int chain_columns = 0, other_columns = 0;
    for (int j = 0; j < n; ++j) {
      t.emplace_back(j, j, 6 + u(gen));
      const bool holes = j % 3 == 0;  // every third column skips rows
      int last = j;
      bool consecutive = true;
      for (int i = j + 1; i <= std::min(n - 1, j + b); ++i) {
        if (holes && (i - j) % 2 == 0) continue;
        consecutive = consecutive && i == last + 1;
        last = i;
        t.emplace_back(i, j, u(gen));
      }
      (consecutive ? chain_columns : other_columns) += 1;
    }
    ASSERT_GT(chain_columns, 0);
    ASSERT_GT(other_columns, 0);
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    VecX s(n), w(n);
    for (int i = 0; i < n; ++i) {
      s[i] = 0.5 + 0.1 * (i % 7);
      w[i] = 1.0 + 0.05 * (i % 5);
    }
    for (double shift : {0.0, 2.5, -9.0}) {
      BandedLdlt f, g;
      f.Analyze(A);
      g.Analyze(A);
      const double* v = A.valuePtr();
      f.Fill(
          A, [&](int k, int i, int j) { return s[i] * v[k] * s[j]; },
          [&](int k, int j) { return s[j] * v[k] * s[j] + shift * w[j]; });
      g.FillScaled(A, v, s.data(), shift, w.data());
      ASSERT_TRUE(f.FactorizeInPlace());
      ASSERT_TRUE(g.FactorizeInPlace());
      SparseMatrix scaled = A;  // S A S + shift W, lower triangle
      for (int j = 0; j < n; ++j)
        for (SparseMatrix::InnerIterator it(scaled, j); it; ++it) {
          it.valueRef() *= s[it.row()] * s[j];
          if (it.row() == j) it.valueRef() += shift * w[j];
        }
      ExpectSolvesWithTheDenseInertia(scaled, f, 1e-12);
      ExpectSolvesWithTheDenseInertia(scaled, g, 1e-12);
      EXPECT_EQ(f.D(), g.D());
    }
  }
}

TEST(BandedLdlt, IsTheFactorOfTheChainTangent) {
  const Problem p(testing::JointScenes(8)[0].scene);
  const TangentModel tangent(p);
  EXPECT_LE(BandedLdlt::HalfBandwidth(tangent.pattern()), StiffnessFactor::kMaxBand);
  VecX g;
  SparseMatrix H;
  tangent.Assemble(testing::RandomConfiguration(p, 0.2, 3), &g, &H);
  StiffnessFactor factor(p, tangent.pattern());
  ASSERT_TRUE(factor.Factorize(H, {}));
  VecX xi;
  factor.SolveScaled(g, &xi);
  // H (S xi_hat) = g, back in tangent coordinates.
  const VecX step = factor.ToTangent(xi);
  EXPECT_LE((H.selfadjointView<Eigen::Lower>() * step - g).norm(), 1e-9 * g.norm());
}

// The factor analyses its pattern at construction and keeps no copy of it with the band: a
// matrix it cannot place (an entry outside the band; off the pattern once a metric indexes the
// values) is refused, not factored wrongly; the kept matrix is S H S on H's own pattern.
TEST(StiffnessFactor, RefusesAMatrixItCannotPlaceAndKeepsTheScaledMatrix) {
  const Problem p(testing::JointScenes(8)[0].scene);
  const TangentModel tangent(p);
  VecX g;
  SparseMatrix H;
  tangent.Assemble(testing::RandomConfiguration(p, 0.2, 3), &g, &H);
  const int n = H.rows(), b = BandedLdlt::HalfBandwidth(H);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < n; ++j) t.emplace_back(j, j, 1.0);
  t.emplace_back(n - 1, n - 2 - b, 1e-3);  // one entry past the band
  SparseMatrix wide(n, n);
  wide.setFromTriplets(t.begin(), t.end());
  StiffnessFactor factor(p, tangent.pattern());
  EXPECT_THROW(factor.Factorize(wide, {}), std::invalid_argument);
  EXPECT_THROW(factor.set_shift_metric(wide), std::invalid_argument);
  // The same column pointers, one row moved inside the band: off the pattern all the same.
  SparseMatrix moved = H;
  for (int j = 0; j < n; ++j) {
    const int last = moved.outerIndexPtr()[j + 1] - 1;
    const int row = moved.innerIndexPtr()[last];
    if (last > moved.outerIndexPtr()[j] && row + 1 < n && row + 1 - j <= b) {
      moved.innerIndexPtr()[last] = row + 1;
      break;
    }
  }
  ASSERT_NE(moved.outerIndexPtr()[n], 0);
  EXPECT_FALSE(std::equal(moved.innerIndexPtr(), moved.innerIndexPtr() + moved.nonZeros(),
                          H.innerIndexPtr()));
  EXPECT_THROW(factor.set_shift_metric(moved), std::invalid_argument);
  factor.set_shift_metric(H);  // on the pattern: accepted
  SparseMatrix diagonal(n, n);
  diagonal.setIdentity();
  EXPECT_THROW(factor.Factorize(diagonal, {}, 1.0), std::invalid_argument);

  StiffnessFactor kept(p, tangent.pattern());
  kept.set_keep_matrix(true);
  ASSERT_TRUE(kept.Factorize(H, {}));
  const VecX& S = kept.scale();
  const SparseMatrix& M = kept.matrix();
  ASSERT_EQ(M.nonZeros(), H.nonZeros());
  double worst = 0;
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(H, j); it; ++it)
      worst = std::max(worst, std::abs(M.coeff(it.row(), j) - S[it.row()] * it.value() * S[j]));
  EXPECT_EQ(worst, 0.0);
}

}  // namespace
}  // namespace jb
