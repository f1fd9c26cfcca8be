// SPDX-License-Identifier: MIT
#include "solvers/slide_bounds.h"

#include <algorithm>

namespace jb {

void ClampSlides(const Problem& problem, VecX* x) {
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kSlide) (*x)[b.offset] = std::clamp((*x)[b.offset], b.lower, b.upper);
}

double FractionToBoundary(const Problem& problem, const VecX& x, const VecX& scale,
                          const VecX& p) {
  double alpha = 1;
  for (const Block& b : problem.blocks()) {
    if (b.kind != BlockKind::kSlide) continue;
    const int i = b.tangent_offset;
    const double v = x[b.offset], d = scale[i] * p[i];
    if (d > 0 && v + d > b.upper) alpha = std::min(alpha, std::max(0.0, (b.upper - v) / d));
    if (d < 0 && v + d < b.lower) alpha = std::min(alpha, std::max(0.0, (b.lower - v) / d));
  }
  return alpha;
}

std::vector<int> BlockedSlides(const Problem& problem, const VecX& x, const VecX& p,
                               const std::vector<int>& held) {
  std::vector<int> blocked;
  for (const Block& b : problem.blocks()) {
    if (b.kind != BlockKind::kSlide) continue;
    const int i = b.tangent_offset;
    if (std::find(held.begin(), held.end(), i) != held.end()) continue;
    const double v = x[b.offset];
    if ((v >= b.upper && p[i] > 0) || (v <= b.lower && p[i] < 0)) blocked.push_back(i);
  }
  return blocked;
}

}  // namespace jb
