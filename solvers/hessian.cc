// SPDX-License-Identifier: MIT
#include "solvers/hessian.h"

#include "solvers/residual.h"

namespace jb {
namespace {

bool IsLength(const Problem& p, int tangent_index) {
  for (const Block& b : p.blocks())
    if (tangent_index >= b.tangent_offset && tangent_index < b.tangent_offset + b.tangent_size)
      return b.kind == BlockKind::kPosition || b.kind == BlockKind::kSlide;
  return false;
}

}  // namespace

ReducedHessian ComputeReducedHessian(const EnergyModel& energy, const VecX& x, double step) {
  const Problem& p = energy.problem();
  ReducedHessian out;
  for (const Block& b : p.blocks()) {
    if (b.kind == BlockKind::kSlide && AtBound(b, x[b.offset])) continue;
    for (int k = 0; k < b.tangent_size; ++k) out.index.push_back(b.tangent_offset + k);
  }
  const int n = static_cast<int>(out.index.size());
  out.H.setZero(n, n);
  VecX xi = VecX::Zero(p.tangent_size()), xp, xm, gp, gm;
  for (int j = 0; j < n; ++j) {
    // Step relative to the coordinate's scale: lengths by the chain length.
    const int t = out.index[j];
    const double hstep = IsLength(p, t) ? step * p.length_scale() : step;
    xi[t] = hstep;
    Retract(p, x, xi, &xp);
    xi[t] = -hstep;
    Retract(p, x, xi, &xm);
    xi[t] = 0;
    energy.Gradient(xp, &gp);
    energy.Gradient(xm, &gm);
    for (int i = 0; i < n; ++i) out.H(i, j) = (gp[out.index[i]] - gm[out.index[i]]) / (2 * hstep);
  }
  out.H = 0.5 * (out.H + out.H.transpose()).eval();
  return out;
}

}  // namespace jb
