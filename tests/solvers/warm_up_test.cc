// SPDX-License-Identifier: MIT
// The warm-up of solvers/warm_up.h: the first solve of a solver (per kinematics) in a process
// first solves the built-in one-element cantilever with a fresh instance, reports that time
// apart as setup_seconds, and leaves the user's solve exactly as an unwarmed solve computes it.
#include "solvers/warm_up.h"

#include <gtest/gtest.h>

#include "solvers/methods/newton_rtr.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

// The element count of every problem a CountingSolver solved, in order.
std::vector<int> g_elements;

class CountingSolver : public Solver {
 public:
  explicit CountingSolver(std::string name) : name_(std::move(name)) {}
  std::string Name() const override { return name_; }
  std::string Description() const override { return "newton-rtr, counting its solves"; }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override {
    int elements = 0;
    for (const BeamSpec& b : problem.scene().beams) elements += b.elements;
    g_elements.push_back(elements);
    *report = NewtonRtrSolver().Solve(problem, options, x);
  }
  std::string name_;
};

TEST(WarmUp, OncePerSolverAndKinematicsApartFromTheSolve) {
  // A name of its own per run, so that the test holds under --gtest_repeat (the set of warmed
  // solvers is the process's).
  static int run = 0;
  const std::string name = "test-warm-up-" + std::to_string(run++);
  RegisterSolver(name, [name] { return std::make_unique<CountingSolver>(name); });
  g_elements.clear();
  Scene s = testing::Chain(1, 6, testing::IsoSection(1e3, 1e3, 1.0, 1.0));
  s.loads = {testing::Load(LoadType::kTipForce, 0, Vec3(0, -0.5, 0.2))};
  const Problem p(s);
  const std::unique_ptr<Solver> solver = MakeSolver(name);

  // Not registered under its name: never warmed. Its solve is the reference.
  const CountingSolver unregistered(name + "-unregistered");
  VecX reference = p.x_ref();
  const Report plain = unregistered.Solve(p, SolverOptions{}, &reference);
  EXPECT_EQ(plain.setup_seconds, 0.0);
  EXPECT_EQ(g_elements, std::vector<int>({6}));

  VecX first = p.x_ref();
  const Report cold = solver->Solve(p, SolverOptions{}, &first);
  EXPECT_EQ(g_elements, std::vector<int>({6, 1, 6}));  // the warm-up's one element, then ours
  EXPECT_GT(cold.setup_seconds, 0.0);
  EXPECT_TRUE(cold.converged()) << cold.message;
  EXPECT_EQ(cold.ToJson().at("setup_seconds").get<double>(), cold.setup_seconds);
  // The warm-up changes nothing the solve computes.
  EXPECT_EQ(first, reference);
  EXPECT_EQ(cold.residual, plain.residual);
  EXPECT_EQ(cold.iterations, plain.iterations);

  VecX second = p.x_ref();
  EXPECT_EQ(solver->Solve(p, SolverOptions{}, &second).setup_seconds, 0.0);
  EXPECT_EQ(g_elements.size(), 4u);  // no warm-up
  EXPECT_EQ(second, reference);

  s.kinematics = Kinematics::kHelicoidal;  // other code: warmed once more
  const Problem h(s);
  VecX y = h.x_ref();
  EXPECT_GT(solver->Solve(h, SolverOptions{}, &y).setup_seconds, 0.0);
  EXPECT_EQ(g_elements, std::vector<int>({6, 1, 6, 6, 1, 6}));
  EXPECT_EQ(WarmUpOnce(*solver, h, SolverOptions{}), 0.0);
  UnregisterSolver(name);
}

}  // namespace
}  // namespace jb
