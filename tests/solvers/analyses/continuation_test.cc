// SPDX-License-Identifier: MIT
// `path` (solvers/analyses/continuation.h) reports the inertia of every point: on a perfect clamped
// column under a compressive dead load the straight state stays an equilibrium at every load
// factor, stable below Euler's load P_cr = pi^2 EI / (4 L^2) and with two negative eigenvalues
// above it (the first mode in each bending plane), so the CSV shows where the path loses
// stability.
#include "solvers/analyses/continuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

TEST(Path, ReportsWhereAPerfectColumnLosesStability) {
  Scene s = Chain(1, 16, IsoSection(1e6, 1e6, 1.0, 1.0));
  const double P_cr = M_PI * M_PI / 4;  // EI = 1, L = 1
  s.loads = {Load(LoadType::kTipForce, 0, Vec3(-P_cr, 0, 0))};
  PathOptions po;
  po.lambda_end = 1.5;
  po.steps = 15;
  // A flow: its steps (G/tau + K)^-1 g keep the symmetry of the straight state (newton-rtr
  // would follow the negative curvature off it and buckle, as it should).
  const auto solver = MakeSolver("gradient-flow-l2");
  const std::vector<PathPoint> path = FollowPath(s, *solver, SolverOptions{}, po);
  ASSERT_EQ(path.size(), 15u);
  for (const PathPoint& p : path) {
    ASSERT_TRUE(p.report.converged()) << p.lambda;
    EXPECT_LT(std::abs(p.tip_W.y()), 1e-12) << p.lambda;  // still straight
    // The discrete P_cr is the continuum one to O(h^2) (0.3 % at N = 16): skip lambda = 1.
    if (std::abs(p.lambda - 1.0) < 0.05) continue;
    // Above P_cr: the first mode twice, in the two bending planes of the isotropic section
    // (the second mode is at 9 P_cr).
    EXPECT_EQ(p.report.negative_eigenvalues, p.lambda < 1 ? 0 : 2) << p.lambda;
    const std::string row = PathCsvRow(p);
    EXPECT_EQ(row.substr(row.size() - 4), p.lambda < 1 ? ",0,1" : ",2,0") << row;
  }
  const std::string header = PathCsvHeader(s);
  EXPECT_EQ(header.substr(header.size() - 27), "negative_eigenvalues,stable");
}

}  // namespace
}  // namespace jb
