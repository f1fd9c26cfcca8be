// SPDX-License-Identifier: MIT
#include "solvers/methods/weak_form_rows.h"

#include <algorithm>

#include "models/energy_model.h"

namespace jb {

WeakFormRows::WeakFormRows(const Problem& problem)
    : problem_(problem), tangent_(problem), rows_(problem.blocks().size()) {
  const auto& blocks = problem.blocks();
  for (size_t b = 0; b < blocks.size(); ++b) rows_[b].reads = {static_cast<int>(b)};
  for (const Term& t : problem.terms())
    for (int b : t.blocks)
      for (int c : t.blocks)
        if (Slot(b, c) < 0) rows_[b].reads.push_back(c);
  for (size_t b = 0; b < blocks.size(); ++b) {
    Row& row = rows_[b];
    std::sort(row.reads.begin(), row.reads.end());
    row.self = Slot(static_cast<int>(b), static_cast<int>(b));
    const bool moment =
        blocks[b].kind == BlockKind::kQuaternion || blocks[b].kind == BlockKind::kAngle;
    row.scale = 1.0 / (problem.force_scale() * (moment ? problem.length_scale() : 1.0));
    row.r.setZero(blocks[b].tangent_size);
    for (int c : row.reads) {
      row.J.push_back(RowMatrix::Zero(blocks[b].tangent_size, blocks[c].size));
      row.Jt.push_back(RowMatrix::Zero(blocks[b].tangent_size, blocks[c].tangent_size));
    }
    for (int k = 0; k < blocks[b].tangent_size; ++k) block_of_.push_back(static_cast<int>(b));
  }
}

int WeakFormRows::Slot(int b, int c) const {
  const auto& r = rows_[b].reads;
  const auto it = std::find(r.begin(), r.end(), c);
  return it == r.end() ? -1 : static_cast<int>(it - r.begin());
}

// The rows are the tangent gradient (models/tangent_model.h) and their Jacobian its exact
// tangent stiffness H (symmetric: at a root it is dR/dxi, and J^T R is exact everywhere since
// the difference, (1/2) [g_q]x on each rotation block, annihilates g_q). Ceres multiplies the
// ambient Jacobian by its PlusJacobian 2 P(q) (d = omega / 2), P = QuaternionTangentMap with
// P^T P = I / 4: the ambient columns 4 H P^T give back 2 H, the Jacobian in d.
void WeakFormRows::Assemble(const VecX& x, bool with_jacobian) {
  if (with_jacobian) {
    tangent_.Assemble(x, &g_, &H_);
    ScatterHessian(H_);
  } else {
    tangent_.Gradient(x, &g_);
  }
  FinishRows(x, with_jacobian);
  has_jacobian_ = with_jacobian;
  stale_ = false;
  ++(with_jacobian ? jacobian_assemblies : residual_assemblies);
}

void WeakFormRows::ScatterHessian(const SparseMatrix& H) {
  for (Row& row : rows_)
    for (RowMatrix& J : row.Jt) J.setZero();
  const auto& blocks = problem_.blocks();
  for (int j = 0; j < H.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(H, j); it; ++it) {
      const int i = it.row(), bi = block_of_[i], bj = block_of_[j];
      const int li = i - blocks[bi].tangent_offset, lj = j - blocks[bj].tangent_offset;
      rows_[bi].Jt[Slot(bi, bj)](li, lj) += it.value();
      if (i != j) rows_[bj].Jt[Slot(bj, bi)](lj, li) += it.value();
    }
  }
}

void WeakFormRows::FinishRows(const VecX& x, bool with_jacobian) {
  const auto& blocks = problem_.blocks();
  for (size_t b = 0; b < rows_.size(); ++b) {
    Row& row = rows_[b];
    const double s = row.held ? 0.0 : row.scale;
    row.r = s * g_.segment(blocks[b].tangent_offset, blocks[b].tangent_size);
    if (!with_jacobian) continue;
    for (size_t k = 0; k < row.reads.size(); ++k) {
      const Block& c = blocks[row.reads[k]];
      if (c.kind == BlockKind::kQuaternion)
        row.J[k] = (4.0 * s) * row.Jt[k] * QuaternionTangentMap(x.data() + c.offset).transpose();
      else
        row.J[k] = s * row.Jt[k];
    }
  }
}

}  // namespace jb
