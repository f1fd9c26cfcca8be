// SPDX-License-Identifier: MIT
#include "solvers/hessian.h"

#include "models/tangent_model.h"
#include "solvers/residual.h"

namespace jb {

ReducedHessian ComputeReducedHessian(const Problem& p, const VecX& x) {
  ReducedHessian out;
  for (const Block& b : p.blocks()) {
    if (b.kind == BlockKind::kSlide && AtBound(b, x[b.offset])) continue;
    for (int k = 0; k < b.tangent_size; ++k) out.index.push_back(b.tangent_offset + k);
  }
  const TangentModel tangent(p);
  VecX g;
  SparseMatrix H;
  tangent.Assemble(x, &g, &H);
  const Eigen::MatrixXd L(H);
  Eigen::MatrixXd full = L.selfadjointView<Eigen::Lower>();
  const int n = static_cast<int>(out.index.size());
  out.H.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.H(i, j) = full(out.index[i], out.index[j]);
  return out;
}

}  // namespace jb
