// SPDX-License-Identifier: MIT
// --trajectory (SolverOptions::record_trajectory): every solver records one residual and one
// energy per iteration, and a converged solve's last recorded residual is below the tolerance
// (the solver_histories figure draws these). ceres-energy's polishing steps were not recorded:
// its history ended at 3.6e-10 on two_link_pivot.yaml while the solve reported 5.6e-16.
#include <gtest/gtest.h>

#include "models/scene/scene_reader.h"
#include "solvers/solver.h"

namespace jb {
namespace {

TEST(Trajectory, EverySolverRecordsItsLastResidual) {
  Scene s = ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml");
  for (BeamSpec& b : s.beams) b.elements = 32;
  const Problem p(s);
  for (const std::string& name : SolverNames()) {
    SolverOptions o;
    o.record_trajectory = true;
    VecX x = p.x_ref();
    const Report r = MakeSolver(name)->Solve(p, o, &x);
    ASSERT_TRUE(r.converged()) << name << "\n" << r.FullReport();
    ASSERT_FALSE(r.residual_trajectory.empty()) << name;
    EXPECT_EQ(r.residual_trajectory.size(), r.energy_trajectory.size()) << name;
    EXPECT_LE(r.residual_trajectory.back(), o.tolerance) << name;
    EXPECT_NEAR(r.energy_trajectory.back(), r.energy, 1e-12 * std::abs(r.energy)) << name;
  }
}

}  // namespace
}  // namespace jb
