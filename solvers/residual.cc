// SPDX-License-Identifier: MIT
#include "solvers/residual.h"

#include <cmath>

namespace jb {

bool AtBound(const Block& b, double v) {
  if (b.kind != BlockKind::kSlide || !std::isfinite(b.upper)) return false;
  const double tol = 1e-12 * std::max(1.0, b.upper);
  return v >= b.upper - tol || v <= b.lower + tol;
}

double EquilibriumResidual(const Problem& problem, const VecX& x, const VecX& g) {
  const double F = problem.force_scale(), M = F * problem.length_scale();
  double r = 0;
  for (const Block& b : problem.blocks()) {
    const double* gb = g.data() + b.tangent_offset;
    switch (b.kind) {
      case BlockKind::kPosition:
        r = std::max(r, Eigen::Map<const Vec3>(gb).norm() / F);
        break;
      case BlockKind::kQuaternion:
        r = std::max(r, Eigen::Map<const Vec3>(gb).norm() / M);
        break;
      case BlockKind::kAngle:
        r = std::max(r, std::abs(gb[0]) / M);
        break;
      case BlockKind::kSlide: {
        const double v = x[b.offset];
        double gi = gb[0];
        if (AtBound(b, v) && ((v > 0 && gi < 0) || (v < 0 && gi > 0))) gi = 0;
        r = std::max(r, std::abs(gi) / F);
        break;
      }
    }
  }
  return r;
}

double EquilibriumResidual(const EnergyModel& energy, const VecX& x) {
  VecX g;
  energy.Gradient(x, &g);
  return EquilibriumResidual(energy.problem(), x, g);
}

}  // namespace jb
