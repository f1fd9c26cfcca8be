// SPDX-License-Identifier: MIT
// `critical` (solvers/analyses/buckling.h) on the sparse tangent at meshes the dense
// eigen-decomposition could not reach: the clamped column of data/scenes/euler_column.yaml (EA =
// GA, so the Reissner critical load is Euler's pi^2 EI / (4 L^2) exactly for this model) at N = 256
// and 1024 has the midpoint rule's order 2, and its mode is the first bending mode (no twist, in
// the plane of the smaller EI).
#include "solvers/analyses/buckling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/scene/scene_reader.h"

namespace jb {
namespace {

TEST(Buckling, SparseCriticalLoadOfTheEulerColumnAtOrderTwo) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/scenes/euler_column.yaml");
  const double exact = M_PI * M_PI / 4;
  double error[2];
  for (int i = 0; i < 2; ++i) {
    BucklingOptions bo;
    bo.elements_override = i == 0 ? 256 : 1024;
    const BucklingResult r = FindCriticalLoad(scene, *MakeSolver("newton-rtr"), {}, bo);
    ASSERT_TRUE(r.found) << r.message;
    error[i] = std::abs(r.lambda_cr - exact) / exact;
    std::printf("N = %d: lambda_cr %.12f, relative error %.3e, %d equilibria\n",
                bo.elements_override, r.lambda_cr, error[i], r.evaluations);
    EXPECT_LT(r.evaluations, bo.max_evaluations);
    // The mode: bending about d1 (EI1 = 1 < EI2 = 2), so transverse displacements along y only.
    const Problem p(scene, {bo.elements_override, r.lambda_cr});
    double y = 0, z = 0;
    for (int n = 1; n <= p.beams()[0].elements; ++n) {
      const int o = p.blocks()[p.beams()[0].PositionBlock(n)].tangent_offset;
      y = std::max(y, std::abs(r.mode_tangent[o + 1]));
      z = std::max(z, std::abs(r.mode_tangent[o + 2]));
    }
    EXPECT_GT(y, 1e3 * z);
  }
  const double order = std::log(error[0] / error[1]) / std::log(4.0);
  EXPECT_NEAR(order, 2.0, 0.05);
}

}  // namespace
}  // namespace jb
