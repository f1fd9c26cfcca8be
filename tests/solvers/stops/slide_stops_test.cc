// SPDX-License-Identifier: MIT
// The stop logic of solvers/stops/slide_stops.h on one bounded slide (B = 0.1): a slide left an
// ulp inside its stop by a fraction-to-boundary step is on the stop, so that a step outward is
// held (BlockedSlides) instead of being cut to a zero step (FractionToBoundary), the cause of a
// trust-region collapse on random chains with stops (tests/solvers/random_chains_test.cc).
#include "solvers/stops/slide_stops.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

TEST(SlideStops, AStepOutwardFromAnUlpInsideIsBlocked) {
  Scene s = Chain(2, 2, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.joints[0] =
      MakeJointSpec("prismatic", {{"axis", Vec3(1, 0, 0)}, {"kappa", 2.0}, {"bound", 0.1}});
  const Problem p(s);
  const Block* slide = nullptr;
  for (const Block& b : p.blocks())
    if (b.kind == BlockKind::kSlide) slide = &b;
  ASSERT_NE(slide, nullptr);
  const VecX scale = VecX::Ones(p.tangent_size());
  for (int side : {1, -1}) {
    const double bound = side > 0 ? slide->upper : slide->lower;
    for (double v : {bound, std::nextafter(bound, 0.0), bound - side * 1e-14}) {
      VecX x = p.x_ref();
      x[slide->offset] = v;
      EXPECT_EQ(StopSide(*slide, v), side) << v;
      VecX step = VecX::Zero(p.tangent_size());
      step[slide->tangent_offset] = side * 1e-3;  // outward
      const std::vector<int> blocked = BlockedSlides(p, x, step, {});
      ASSERT_EQ(blocked.size(), 1u) << v;
      EXPECT_EQ(blocked[0], slide->tangent_offset);
      EXPECT_TRUE(BlockedSlides(p, x, step, blocked).empty());  // held already
      EXPECT_LE(FractionToBoundary(p, x, scale, step), 1e-10);  // what the hold avoids
      step[slide->tangent_offset] = -side * 1e-3;               // inward: free
      EXPECT_TRUE(BlockedSlides(p, x, step, {}).empty()) << v;
      EXPECT_EQ(FractionToBoundary(p, x, scale, step), 1.0);
    }
    // Off the stop by more than its rounding band: free both ways.
    VecX x = p.x_ref();
    x[slide->offset] = bound - side * 1e-6;
    VecX step = VecX::Zero(p.tangent_size());
    step[slide->tangent_offset] = side * 1e-3;
    EXPECT_TRUE(BlockedSlides(p, x, step, {}).empty());
    EXPECT_NEAR(FractionToBoundary(p, x, scale, step), 1e-3, 1e-9);
  }
}

}  // namespace
}  // namespace jb
