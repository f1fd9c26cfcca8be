// SPDX-License-Identifier: MIT
#include "solvers/measure/force_residual.h"

#include <cmath>

#include "solvers/stops/slide_stops.h"

namespace jb {

double ForceResidual(const Problem& problem, const VecX& x, const VecX& g) {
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
      case BlockKind::kSlide:
        r = std::max(r, PushedOutward(b, x[b.offset], gb[0]) ? 0.0 : std::abs(gb[0]) / F);
        break;
    }
  }
  return r;
}

double ForceResidual(const EnergyModel& energy, const VecX& x) {
  VecX g;
  energy.Gradient(x, &g);
  return ForceResidual(energy.problem(), x, g);
}

}  // namespace jb
