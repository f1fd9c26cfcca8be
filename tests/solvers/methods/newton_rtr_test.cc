// SPDX-License-Identifier: MIT
// newton-rtr (solvers/methods/newton_rtr.h):
//   * every solver with its default options on every example scene converges, to the tip of
//     newton-rtr within 10x the tolerance, and newton-rtr reports a stable state;
//   * newton-rtr converges quadratically near the solution: r_{k+1} <= C r_k^1.8;
//   * its steps, and those of ceres-equilibrium and the implicit flows, do not grow with the
//     slenderness (EA L^2/EI = 1e4 ... 1e8) or the mesh (N = 16, 256).
#include "solvers/methods/newton_rtr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bench/cases/analytic_case.h"
#include "models/scene/scene_reader.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

Vec3 Tip(const Problem& p, const VecX& x) { return NodeFrames(p, x).back().back().r_W; }

TEST(NewtonRtr, EverySolverWithDefaultOptionsOnEveryExampleScene) {
  for (const std::string& file : ExampleScenes()) {
    const Problem p(ReadSceneFile(file));
    SolverOptions o;  // defaults: tolerance 1e-10, the solver's own caps
    VecX x_ref_sol = p.x_ref();
    const Report ref = NewtonRtrSolver().Solve(p, o, &x_ref_sol);
    ASSERT_TRUE(ref.converged()) << file << "\n" << ref.FullReport();
    EXPECT_EQ(ref.negative_eigenvalues, 0) << file;
    for (const std::string& name : SolverNames()) {
      const auto solver = MakeSolver(name);
      VecX x = p.x_ref();
      const Report r = solver->Solve(p, o, &x);
      EXPECT_TRUE(r.converged()) << file << " " << name << "\n" << r.FullReport();
      EXPECT_LE((Tip(p, x) - Tip(p, x_ref_sol)).norm(), 10 * o.tolerance * p.length_scale())
          << file << " " << name;
    }
  }
}

// The chord-rotating retraction (models/chord_retraction.h): a step that turns the links does
// not stretch them, so Newton's step count does not grow with the slenderness EA L^2 / EI or
// the mesh (with the additive retraction newton-rtr took 43, 187, 926 steps at EA = 1e4, 1e6,
// 1e8, N = 32, and the implicit flows ~1400). Every Newton-class solver and both implicit flows
// reach the tolerance 1e-10 of the measure within 12 steps, at the tip of newton-rtr.
TEST(NewtonRtr, StepsDoNotGrowWithSlendernessOrMesh) {
  const Scene base = ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml");
  for (double EA : {1e4, 1e6, 1e8}) {
    Scene scene = base;
    for (BeamSpec& b : scene.beams) {
      b.section.EA = EA;
      b.section.GA1 = b.section.GA2 = EA;
    }
    for (int N : {16, 256}) {
      const Problem p(scene, {N});
      SolverOptions o;
      VecX x_rtr = p.x_ref();
      const Report ref = NewtonRtrSolver().Solve(p, o, &x_rtr);
      ASSERT_TRUE(ref.converged()) << EA << " " << N << "\n" << ref.FullReport();
      for (const char* name :
           {"newton-rtr", "ceres-equilibrium", "gradient-flow-h1", "gradient-flow-l2"}) {
        VecX x = p.x_ref();
        const Report r = MakeSolver(name)->Solve(p, o, &x);
        EXPECT_TRUE(r.converged()) << name << " EA " << EA << " N " << N << "\n" << r.FullReport();
        EXPECT_LE(r.iterations, 12) << name << " EA " << EA << " N " << N;
        EXPECT_LE((Tip(p, x) - Tip(p, x_rtr)).norm(), 10 * o.tolerance * p.length_scale())
            << name << " EA " << EA << " N " << N;
      }
    }
  }
}

TEST(NewtonRtr, ConvergesQuadraticallyNearTheSolution) {
  for (const char* f : {"two_link_pivot.yaml", "cantilever_moment.yaml", "cylindrical.yaml"}) {
    const Problem p(ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/" + f));
    SolverOptions o;
    o.tolerance = 1e-12;
    o.record_trajectory = true;
    VecX x = p.x_ref();
    const Report r = NewtonRtrSolver().Solve(p, o, &x);
    ASSERT_TRUE(r.converged()) << f << "\n" << r.FullReport();
    const std::vector<double>& t = r.residual_trajectory;
    int tail = 0;
    for (size_t k = 0; k + 1 < t.size(); ++k) {
      if (!(t[k] < 1e-3) || !(t[k + 1] > 1e-14) || t[k + 1] == t[k]) continue;  // rejections repeat
      EXPECT_LE(t[k + 1], 10 * std::pow(t[k], 1.8)) << f << " step " << k;
      ++tail;
    }
    EXPECT_GE(tail, 1) << f;
  }
}

// The scenes on which ceres-equilibrium got lost, from the stress-free state without
// load stepping, to the tolerance 1e-12: newton-rtr and ceres-equilibrium reach a stable
// equilibrium, the minimum that ceres-energy (a descent method) finds, and on the 45-degree bend
// the tip of the shooting reference to the discretisation error.
TEST(NewtonRtr, ConvergesWhereCeresEquilibriumGotLost) {
  struct Named {
    std::string name;
    Scene scene;
    const AnalyticCase* exact = nullptr;
  };
  const auto bend = MakeCase("curved-cantilever-45-600");
  std::vector<Named> scenes;
  scenes.push_back({"bend45", bend->BuildScene(64), bend.get()});
  {
    Scene s = Chain(2, 64, IsoSection(1e4, 1e4, 1.0, 1.0));  // linear pivot, kappa 3, force 4
    s.joints[0] = JointSpec::Pivot(0, 3.0, PivotLaw::kLinear);
    s.loads = {Load(LoadType::kTipForce, 1, Vec3(0, -4.0, 0))};
    scenes.push_back({"linear-pivot-chain", s});
  }
  for (int n : {16, 64}) {  // a pin: no stiffness at all in the reference state
    Scene s = Chain(1, n, IsoSection(1e4, 1e4, 1.0, 1.0));
    s.support.type = SupportType::kPivot;
    s.support.axis_W = Vec3(0, 0, 1);
    s.loads = {Load(LoadType::kDistributedForce, 0, Vec3(0, -1.0, 0)),
               Load(LoadType::kTipForce, 0, Vec3(0.5, 0, 0))};
    scenes.push_back({"pivot-support-" + std::to_string(n), s});
  }
  for (const Named& c : scenes) {
    const Problem p(c.scene);
    SolverOptions o;
    o.tolerance = 1e-12;
    VecX x_energy = p.x_ref();
    const Report energy = MakeSolver("ceres-energy")->Solve(p, SolverOptions{}, &x_energy);
    ASSERT_TRUE(energy.converged()) << c.name << "\n" << energy.FullReport();
    for (const char* name : {"newton-rtr", "ceres-equilibrium"}) {
      VecX x = p.x_ref();
      const Report r = MakeSolver(name)->Solve(p, o, &x);
      std::printf("[%s] %s\n", c.name.c_str(), r.BriefReport().c_str());
      ASSERT_TRUE(r.converged()) << c.name << " " << name << "\n" << r.FullReport();
      EXPECT_EQ(r.negative_eigenvalues, 0) << c.name << " " << name;
      EXPECT_LT(r.energy, 0.0) << c.name << " " << name;
      EXPECT_NEAR(r.energy, energy.energy, 1e-9 * std::max(1.0, std::abs(energy.energy)))
          << c.name << " " << name;
      EXPECT_LT((Tip(p, x) - Tip(p, x_energy)).norm(), 1e-8 * p.length_scale())
          << c.name << " " << name;
      // The 45-degree bend: the tip error against the shooting reference falls at the
      // midpoint rule's order 2 (pre-asymptotic at N = 32 -> 64).
      if (c.exact) {
        const Problem coarse(bend->BuildScene(32));
        VecX xc = coarse.x_ref();
        ASSERT_TRUE(MakeSolver(name)->Solve(coarse, o, &xc).converged());
        const double e32 = c.exact->Error(coarse, xc), e64 = c.exact->Error(p, x);
        std::printf("  45-degree bend, %s: tip error %.3g (N = 32), %.3g (N = 64), order %.2f\n",
                    name, e32, e64, std::log2(e32 / e64));
        EXPECT_GT(std::log2(e32 / e64), 1.6) << name;
        EXPECT_LT(std::log2(e32 / e64), 2.4) << name;
      }
    }
  }
}

// The compressed elastica of the default suite, where right answers were called failures:
// newton-rtr's trust region collapsed on the rounding of J_0 (|J_0| = 3.3e-3 is a near-
// cancellation of terms of size F_s L) at N = 512, 1024, and ceres-energy's Gauss-Newton
// polish stalled at 1e-9 at every N. Both now reach 1e-12, and the error is the discretisation
// error: order 2 between N = 64 and 512.
TEST(NewtonRtr, CompressedElasticaConvergesToTheRoundingFloor) {
  const auto c = MakeCase("elastica-30");
  for (const char* name : {"newton-rtr", "ceres-energy"}) {
    double error[2];
    for (int i = 0; i < 2; ++i) {
      const Problem p(c->BuildScene(i == 0 ? 64 : 512));
      VecX x = c->InitialGuess(p);
      SolverOptions o;
      o.tolerance = 1e-12;
      const Report r = MakeSolver(name)->Solve(p, o, &x);
      ASSERT_TRUE(r.converged()) << name << "\n" << r.FullReport();
      error[i] = c->Error(p, x);
    }
    const double order = std::log(error[0] / error[1]) / std::log(8.0);
    std::printf("elastica-30, %s: error %.3g (N = 64), %.3g (N = 512), order %.3f\n", name,
                error[0], error[1], order);
    EXPECT_NEAR(order, 2.0, 0.05) << name;
  }
}

}  // namespace
}  // namespace jb
