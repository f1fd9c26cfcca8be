// SPDX-License-Identifier: MIT
// The value-less pattern (models/sparsity_pattern.h) against Eigen's own compressed matrix: the
// slot of every stored entry, on a chain's pattern (consecutive rows per column: the offset
// path) and on one with gaps (the search path); a zero matrix on the pattern has its structure.
#include "models/sparsity_pattern.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "models/problem.h"
#include "models/tangent_model.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

// Every stored (i, j) of m's lower triangle: CheckedSlotOf gives the index of its value.
void ExpectSlotsOfEveryEntry(const SparseMatrix& m, PatternView p) {
  for (int j = 0; j < m.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(m, j); it; ++it)
      if (it.row() >= j) {
        const int k = CheckedSlotOf(p, static_cast<int>(it.row()), j, "test");
        ASSERT_EQ(m.valuePtr()[k], it.value()) << it.row() << ", " << j;
        // A column's slots (the scatter's path): the same index, whether the column's rows are
        // consecutive (an offset) or not (a search).
        ASSERT_EQ(ColumnSlots(p, j)(static_cast<int>(it.row())), k) << it.row() << ", " << j;
      }
}

TEST(SparsityPattern, SlotsOfAChainsTangentPattern) {
  for (const auto& named : jb::testing::CoverageScenes()) {
    SCOPED_TRACE(named.name);
    const Problem p(named.scene);
    const TangentModel tangent(p);
    SparseMatrix m = ZeroMatrixOn(tangent.pattern());
    EXPECT_EQ(m.nonZeros(), tangent.pattern().nonZeros());
    for (int k = 0; k < m.nonZeros(); ++k) m.valuePtr()[k] = k + 1;  // distinct values
    ExpectSlotsOfEveryEntry(m, tangent.pattern());
  }
}

TEST(SparsityPattern, SlotsOfAPatternWithGaps) {
  std::mt19937 rng(7);
  std::bernoulli_distribution keep(0.3);
  const int n = 40;
  std::vector<Eigen::Triplet<double>> t;
  int value = 1;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i)
      if (i == j || keep(rng)) t.emplace_back(i, j, value++);
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  ExpectSlotsOfEveryEntry(m, m);
  // Pairs not stored: before a column's first row, after its last, in a gap, in an empty
  // column's place (the last column holds only its diagonal here): none is found.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool stored = m.coeff(std::max(i, j), std::min(i, j)) != 0 && i >= j;
      const int k = SlotInColumn(m, m.outerIndexPtr()[j], m.outerIndexPtr()[j + 1], i);
      if (stored)
        EXPECT_GE(k, 0);
      else
        EXPECT_EQ(k, -1) << i << ", " << j;
    }
  EXPECT_THROW(CheckedSlotOf(m, 0, 1, "test"), std::logic_error);  // above the diagonal
  SparseMatrix empty_last(3, 3);                                   // column 2 stores nothing
  empty_last.insert(0, 0) = 1;
  empty_last.insert(2, 0) = 2;
  empty_last.insert(1, 1) = 3;
  empty_last.makeCompressed();
  EXPECT_EQ(SlotInColumn(empty_last, 3, 3, 2), -1);
  EXPECT_THROW(CheckedSlotOf(empty_last, 2, 2, "test"), std::logic_error);
  EXPECT_EQ(CheckedSlotOf(empty_last, 2, 0, "test"), 1);
  const SparseMatrix z = ZeroMatrixOn(m);
  EXPECT_EQ(z.nonZeros(), m.nonZeros());
  EXPECT_EQ((z - 0 * m).norm(), 0.0);
  EXPECT_TRUE(std::equal(z.innerIndexPtr(), z.innerIndexPtr() + z.nonZeros(), m.innerIndexPtr()));
}

}  // namespace
}  // namespace jb
