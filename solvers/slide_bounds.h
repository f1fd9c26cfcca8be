// SPDX-License-Identifier: MIT
// Steps against the slides' stops -B <= delta <= B (DESIGN.md §1, (31)): the pieces the
// solvers share to keep an iterate feasible without stretching what is downstream of a slide.
#pragma once

#include <vector>

#include "models/problem.h"

namespace jb {

// Every slide of x into its bounds (the rounding of a step that ends on a stop).
void ClampSlides(const Problem& problem, VecX* x);

// The largest alpha <= 1 such that the slides of x + alpha diag(scale) p stay within their
// bounds (the fraction to the boundary; scale = 1 for tangent steps). Clamping a slide alone
// would leave the positions downstream of it moved by the whole step: on
// data/scenes/prismatic_stop.yaml that stretched the first element of the second beam by a
// third, J_0 from 0 to 16 in one step.
double FractionToBoundary(const Problem& problem, const VecX& x, const VecX& scale,
                          const VecX& p);

// Tangent indices of the slides of x on a bound that the step p pushes outward and that are
// not in `held`: to be held and the step recomputed (a fraction to the boundary would be 0).
std::vector<int> BlockedSlides(const Problem& problem, const VecX& x, const VecX& p,
                               const std::vector<int>& held);

}  // namespace jb
