// SPDX-License-Identifier: MIT
// The fixed scene of the microbenchmarks (fixed inputs), built inline with the
// helpers of tests/test_scenes.h. It is data/scenes/two_link_pivot.yaml with a variable mesh.
#pragma once

#include "models/scene/scene.h"
#include "tests/test_scenes.h"

namespace jb::micro {

// Two beams of length 1 (L) along x, clamped at the origin (8); section EA = GA = 1e4 (F),
// EI = GJ = 1 (F L^2); a pivot joint (12)-(15) sharing director d_1 (world z: the default normal
// of direction [1, 0, 0]) with the cosine law Q = kappa (1 - cos phi) of (25), kappa = 2
// (F L / rad); a dead tip force F = [0, -1, 0] (F) at the free end of beam 2 (10).
inline Scene TwoLinkPivot(int elements_per_beam, Kinematics kinematics) {
  Scene s = testing::Chain(2, elements_per_beam, testing::IsoSection(1e4, 1e4, 1.0, 1.0));
  s.name = "two-link-pivot";
  s.joints[0] = JointSpec::Pivot(/*axis=*/0, /*kappa=*/2.0, PivotLaw::kCosine);
  s.loads = {testing::Load(LoadType::kTipForce, 1, Vec3(0, -1, 0))};
  s.kinematics = kinematics;
  return s;
}

inline const char* KinematicsName(Kinematics k) {
  return k == Kinematics::kMidpoint ? "midpoint" : "helicoidal";
}

}  // namespace jb::micro
