// SPDX-License-Identifier: MIT
// The Ceres solvers' iteration callback (solvers/methods/ceres_common.h): it ends a solve on the
// tolerance, and with the stall rule once the measure sits below sqrt(tolerance) without halving;
// ceres-energy then polishes. The state is held fixed here, so the measure the callback computes
// is the same number at every iteration and the rule's count is exact.
#include "solvers/methods/ceres_common.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/scene/scene_reader.h"
#include "solvers/measure/convergence.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

Scene BentCantilever() {
  Scene s = Chain(1, 8, IsoSection(100.0, 100.0, 1.0, 1.0));
  s.loads = {Load(LoadType::kTipForce, 0, Vec3(0, -0.5, 0))};
  return s;
}

// A state whose measure r0 lies in (1e-14, 1e-3): newton-rtr stopped early.
struct NearState {
  VecX x;
  double r0;
};

NearState NearlySolved(const Problem& p) {
  NearState out{p.x_ref(), 0};
  SolverOptions o;
  o.tolerance = 1e-3;
  MakeSolver("newton-rtr")->Solve(p, o, &out.x);
  out.r0 = ConvergenceMeasure(p).Measure(out.x).residual;
  return out;
}

ceres::IterationSummary Iteration(int i) {
  ceres::IterationSummary s;
  s.iteration = i;
  s.step_is_successful = true;  // the rule reads the measure, not Ceres' verdict
  return s;
}

TEST(ResidualCallback, StallEndsTheSolveAfterExactlyKIterationsWithoutHalving) {
  const Scene scene = BentCantilever();
  const Problem p(scene);
  const NearState s = NearlySolved(p);
  ASSERT_GT(s.r0, 1e-14);
  ASSERT_LT(s.r0, 1e-3);
  const ConvergenceMeasure measure(p);
  SolverOptions o;
  o.tolerance = s.r0 / 10;  // not converged, and r0 <= sqrt(tolerance)
  ASSERT_LE(s.r0, std::sqrt(o.tolerance));
  Report report;
  for (int k : {1, 4, 7}) {
    ResidualCallback callback(measure, &s.x, o, &report, k);
    for (int i = 0; i < k; ++i) {
      EXPECT_EQ(callback(Iteration(i)), ceres::SOLVER_CONTINUE) << "k " << k << " i " << i;
      EXPECT_FALSE(callback.stalled());
    }
    EXPECT_EQ(callback(Iteration(k)), ceres::SOLVER_TERMINATE_SUCCESSFULLY) << "k " << k;
    EXPECT_TRUE(callback.stalled());
    callback.DisableStall();
    EXPECT_FALSE(callback.stalled());
    for (int i = 0; i < 20; ++i) EXPECT_EQ(callback(Iteration(i)), ceres::SOLVER_CONTINUE);
  }
}

TEST(ResidualCallback, NoStallAboveSqrtToleranceNorWithoutTheRuleAndSuccessOnTheTolerance) {
  const Scene scene = BentCantilever();
  const Problem p(scene);
  const NearState s = NearlySolved(p);
  const ConvergenceMeasure measure(p);
  Report report;
  SolverOptions far;
  far.tolerance = s.r0 * s.r0 / 10;  // sqrt(tolerance) < r0: outside the polish's reach
  ResidualCallback above(measure, &s.x, far, &report, 4);
  SolverOptions near;
  near.tolerance = s.r0 / 10;
  ResidualCallback off(measure, &s.x, near, &report, 0);
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(above(Iteration(i)), ceres::SOLVER_CONTINUE);
    EXPECT_EQ(off(Iteration(i)), ceres::SOLVER_CONTINUE);
  }
  EXPECT_FALSE(above.stalled());
  EXPECT_FALSE(off.stalled());
  SolverOptions met;
  met.tolerance = 2 * s.r0;
  ResidualCallback done(measure, &s.x, met, &report, 4);
  EXPECT_EQ(done(Iteration(0)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_FALSE(done.stalled());
}

// data/scenes/two_link_pivot.yaml: without the rule Ceres' LM sits at a measure of 3.6e-10 for
// 25 iterations until its parameter tolerance ends the pass; with it, ceres-energy hands over to
// the polish after four. Which of the two ends Ceres' pass (the rule, or its function tolerance
// one iteration earlier) depends on the last digits of the floor (3.6423e-10 in the command line,
// 3.6417e-10 in this binary, whose inlined Eigen code rounds differently), so the test asserts
// what either way must hold: the tolerance is reached, at newton-rtr's minimiser.
TEST(CeresEnergy, AStallNearTheMinimiserIsPolishedToTheTolerance) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml");
  const Problem p(scene);
  SolverOptions o;  // the default tolerance, 1e-10
  VecX x = p.x_ref(), y = p.x_ref();
  const Report r = MakeSolver("ceres-energy")->Solve(p, o, &x);
  const Report n = MakeSolver("newton-rtr")->Solve(p, o, &y);
  ASSERT_TRUE(r.converged()) << r.message;
  ASSERT_TRUE(n.converged()) << n.message;
  EXPECT_NE(r.message.find("polishing"), std::string::npos) << r.message;
  EXPECT_LE(ConvergenceMeasure(p).Measure(x).residual, o.tolerance);
  EXPECT_LT((x - y).lpNorm<Eigen::Infinity>(), 1e-8);
}

}  // namespace
}  // namespace jb
