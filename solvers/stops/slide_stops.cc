// SPDX-License-Identifier: MIT
#include "solvers/stops/slide_stops.h"

#include <algorithm>
#include <cmath>

namespace jb {

int StopSide(const Block& b, double v, double band) {
  if (b.kind != BlockKind::kSlide || !std::isfinite(b.upper)) return 0;
  const double tol = std::max(kStopRounding * std::max(1.0, b.upper), band * b.upper);
  const double to_upper = b.upper - v, to_lower = v - b.lower;
  if (to_upper > tol && to_lower > tol) return 0;
  return to_upper <= to_lower ? 1 : -1;
}

bool PushedOutward(const Block& b, double v, double g, double band) {
  const int side = StopSide(b, v, band);
  return (side > 0 && g < 0) || (side < 0 && g > 0);
}

bool PulledInward(const Block& b, double v, double g, double band) {
  const int side = StopSide(b, v, band);
  return (side > 0 && g > 0) || (side < 0 && g < 0);
}

std::vector<int> ActiveStops(const Problem& problem, const VecX& x, const VecX& g) {
  std::vector<int> held;
  for (const Block& b : problem.blocks())
    if (PushedOutward(b, x[b.offset], g[b.tangent_offset])) held.push_back(b.tangent_offset);
  return held;
}

void ClampSlides(const Problem& problem, VecX* x) {
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kSlide) (*x)[b.offset] = std::clamp((*x)[b.offset], b.lower, b.upper);
}

double FractionToBoundary(const Problem& problem, const VecX& x, const VecX& scale, const VecX& p) {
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
    // On the stop within its rounding band, not only exactly: a step cut by the fraction to the
    // boundary can leave the slide an ulp inside, where a step outward would be cut to ~1e-16
    // and the trust region would collapse.
    const int side = StopSide(b, x[b.offset]);
    if ((side > 0 && p[i] > 0) || (side < 0 && p[i] < 0)) blocked.push_back(i);
  }
  return blocked;
}

}  // namespace jb
