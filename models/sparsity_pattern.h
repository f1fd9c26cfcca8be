// SPDX-License-Identifier: MIT
// The sparsity pattern of a symmetric matrix's lower triangle, without values: what the
// tangent model fixes at construction (models/tangent_model.h) and what the factor's symbolic
// analysis, the retraction's value slots and the flow metric read. It keeps no values (8 of
// the 12 bytes per entry of a matrix on the pattern).
//
// SparsityPattern owns the compressed-column arrays (column pointers, sorted row indices);
// PatternView is a non-owning view of either a SparsityPattern or a compressed Eigen matrix, so
// that a function reading a pattern takes both.
#pragma once

#include <Eigen/SparseCore>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace jb {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SparsityPattern {
 public:
  SparsityPattern() = default;
  // outer: n + 1 column pointers; inner: the rows of each column, sorted.
  SparsityPattern(std::vector<int> outer, std::vector<int> inner)
      : outer_(std::move(outer)), inner_(std::move(inner)) {}
  int rows() const { return outer_.empty() ? 0 : static_cast<int>(outer_.size()) - 1; }
  int nonZeros() const { return static_cast<int>(inner_.size()); }
  const int* outerIndexPtr() const { return outer_.data(); }
  const int* innerIndexPtr() const { return inner_.data(); }

 private:
  std::vector<int> outer_, inner_;
};

struct PatternView {
  PatternView(const SparsityPattern& p)  // NOLINT: implicit, as the functions taking it read
      : n(p.rows()), outer(p.outerIndexPtr()), inner(p.innerIndexPtr()) {}
  PatternView(const SparseMatrix& m)  // NOLINT: a compressed matrix's pattern
      : n(static_cast<int>(m.outerSize())), outer(m.outerIndexPtr()), inner(m.innerIndexPtr()) {
    if (!m.isCompressed()) throw std::invalid_argument("PatternView: an uncompressed matrix");
  }
  int nonZeros() const { return n ? outer[n] : 0; }
  int n;
  const int* outer;
  const int* inner;
};

// The index in the values of the entry (i, j) of column j, if stored; else -1. A column of a
// chain's pattern holds consecutive rows (a node's coordinates, the next node's, a joint's
// between them): the slot is then an offset from the column's first row, checked; otherwise a
// search of the column. `begin` and `end` are column j's range (outer[j], outer[j + 1]), so
// that a caller scattering a whole column reads them once.
inline int SlotInColumn(PatternView p, int begin, int end, int i) {
  if (begin == end) return -1;
  const int k = begin + (i - p.inner[begin]);
  if (k >= begin && k < end && p.inner[k] == i) return k;
  const int* it = std::lower_bound(p.inner + begin, p.inner + end, i);
  return it != p.inner + end && *it == i ? static_cast<int>(it - p.inner) : -1;
}

// The same for any column; throws std::logic_error (naming `who`) when (i, j) is not stored.
inline int CheckedSlotOf(PatternView p, int i, int j, const char* who) {
  const int k = SlotInColumn(p, p.outer[j], p.outer[j + 1], i);
  if (k < 0) throw std::logic_error(std::string(who) + ": an entry outside the pattern");
  return k;
}

// The slots of one column j, for a caller scattering into it: the column's range is read once,
// and when its rows are consecutive (every column of a chain's pattern) the slot of row i is
// an unchecked offset from the first row, for pairs the caller knows to be stored (a term's own
// pairs; pairs validated once with CheckedSlotOf). Otherwise a search: SlotInColumn, -1 when
// (i, j) is not stored.
struct ColumnSlots {
  ColumnSlots(PatternView pattern, int j)
      : p(pattern), begin(pattern.outer[j]), end(pattern.outer[j + 1]) {
    first = begin < end ? p.inner[begin] : 0;
    consecutive = begin < end && p.inner[end - 1] - first == end - 1 - begin;
  }
  int operator()(int i) const {
    return consecutive ? begin + (i - first) : SlotInColumn(p, begin, end, i);
  }
  PatternView p;
  int begin, end, first = 0;
  bool consecutive = false;
};

// *m becomes a matrix on the pattern, every value zero, in place (no temporary of its size).
inline void SetZeroMatrixOn(PatternView p, SparseMatrix* m) {
  m->resize(p.n, p.n);
  m->data().clear();
  m->data().squeeze();
  m->resizeNonZeros(p.nonZeros());
  std::copy(p.outer, p.outer + p.n + 1, m->outerIndexPtr());
  std::copy(p.inner, p.inner + p.nonZeros(), m->innerIndexPtr());
  std::fill(m->valuePtr(), m->valuePtr() + p.nonZeros(), 0.0);
}

inline SparseMatrix ZeroMatrixOn(PatternView p) {
  SparseMatrix m;
  SetZeroMatrixOn(p, &m);
  return m;
}

}  // namespace jb
