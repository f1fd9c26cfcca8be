// SPDX-License-Identifier: MIT
// The stops of the slides, -B <= delta <= B ((33) for the prismatic joint, (37) for the
// cylindrical one): when a slide is on a stop, when the energy pushes it outward (the KKT rule
// every solver and the convergence measure apply), and how a step is kept feasible without
// stretching what is downstream of the slide.
//
// A slide on a stop whose energy gradient pushes it outward has a KKT multiplier >= 0: it is
// held there (its coordinate leaves the step and the measure). One pulled inward is free.
#pragma once

#include <vector>

#include "models/problem.h"

namespace jb {

// Rounding band of "on the stop": 1e-12 max(1, B).
inline constexpr double kStopRounding = 1e-12;

// The stop of slide block b that the value v is on: +1 the upper, -1 the lower, 0 neither (also
// 0 for a block that is not a bounded slide). "On" means within kStopRounding max(1, B), or
// within band B when band is larger (a solver whose steps approach a stop without reaching it).
int StopSide(const Block& b, double v, double band = 0);
inline bool AtBound(const Block& b, double v) { return StopSide(b, v) != 0; }

// Whether the energy gradient g (dJ_0/d delta) pushes slide b, on a stop, outward.
bool PushedOutward(const Block& b, double v, double g, double band = 0);
// Whether it pulls slide b, on a stop, back inside.
bool PulledInward(const Block& b, double v, double g, double band = 0);

// The active stops at x for the tangent gradient g: the slides PushedOutward, as tangent indices.
std::vector<int> ActiveStops(const Problem& problem, const VecX& x, const VecX& g);

// Every slide of x into its bounds (the rounding of a step that ends on a stop).
void ClampSlides(const Problem& problem, VecX* x);

// The largest alpha <= 1 such that the slides of x + alpha diag(scale) p stay within their
// bounds (the fraction to the boundary; scale = 1 for tangent steps). Clamping a slide alone
// would leave the positions downstream of it moved by the whole step and stretch the first
// element of the child beam.
double FractionToBoundary(const Problem& problem, const VecX& x, const VecX& scale, const VecX& p);

// Tangent indices of the slides of x on a bound (StopSide, band 0) that the step p pushes
// outward and that are not in `held`: to be held and the step recomputed (a fraction to the
// boundary would be 0).
std::vector<int> BlockedSlides(const Problem& problem, const VecX& x, const VecX& p,
                               const std::vector<int>& held);

}  // namespace jb
