// SPDX-License-Identifier: MIT
// The warm-up of solvers/warm_up.h: the first solve of a solver (per kinematics) in a process
// first solves the built-in one-element cantilever, reports that time apart as setup_seconds,
// and leaves the user's solve exactly as it would be warm.
#include "solvers/warm_up.h"

#include <gtest/gtest.h>

#include "solvers/methods/newton_rtr.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

// Counts its solves and the element count of the last problem it saw.
int g_calls = 0, g_last_elements = 0;

class CountingSolver : public Solver {
 public:
  std::string Name() const override { return "test-warm-up"; }
  std::string Description() const override { return "newton-rtr, counting its solves"; }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override {
    ++g_calls;
    g_last_elements = 0;
    for (const BeamSpec& b : problem.scene().beams) g_last_elements += b.elements;
    *report = NewtonRtrSolver().Solve(problem, options, x);
  }
};

TEST(WarmUp, OncePerSolverAndKinematicsApartFromTheSolve) {
  RegisterSolver("test-warm-up", [] { return std::make_unique<CountingSolver>(); });
  Scene s = testing::Chain(1, 6, testing::IsoSection(1e3, 1e3, 1.0, 1.0));
  s.loads = {testing::Load(LoadType::kTipForce, 0, Vec3(0, -0.5, 0.2))};
  const Problem p(s);
  const std::unique_ptr<Solver> solver = MakeSolver("test-warm-up");

  VecX first = p.x_ref();
  const Report cold = solver->Solve(p, SolverOptions{}, &first);
  EXPECT_EQ(g_calls, 2);  // the warm-up's solve, then the scene's
  EXPECT_EQ(g_last_elements, 6);
  EXPECT_GT(cold.setup_seconds, 0.0);
  EXPECT_TRUE(cold.converged()) << cold.message;
  EXPECT_EQ(cold.ToJson().at("setup_seconds").get<double>(), cold.setup_seconds);

  VecX second = p.x_ref();
  const Report warm = solver->Solve(p, SolverOptions{}, &second);
  EXPECT_EQ(g_calls, 3);  // no warm-up
  EXPECT_EQ(warm.setup_seconds, 0.0);
  // The warm-up changes nothing the solve computes.
  EXPECT_EQ(first, second);
  EXPECT_EQ(cold.residual, warm.residual);
  EXPECT_EQ(cold.iterations, warm.iterations);

  s.kinematics = Kinematics::kHelicoidal;  // other code: warmed once more
  const Problem h(s);
  VecX y = h.x_ref();
  EXPECT_GT(solver->Solve(h, SolverOptions{}, &y).setup_seconds, 0.0);
  EXPECT_EQ(g_calls, 5);
  EXPECT_EQ(WarmUpOnce(*solver, h, SolverOptions{}), 0.0);
  UnregisterSolver("test-warm-up");

  // The warm-up runs a fresh instance from the registry, never the caller's (which may carry an
  // observer of its own problem): a solver not registered under its name is not warmed.
  class Unregistered : public CountingSolver {
   public:
    std::string Name() const override { return "test-warm-up-unregistered"; }
  };
  VecX z = p.x_ref();
  EXPECT_EQ(Unregistered().Solve(p, SolverOptions{}, &z).setup_seconds, 0.0);
  EXPECT_EQ(g_calls, 6);
  EXPECT_EQ(z, first);
}

}  // namespace
}  // namespace jb
