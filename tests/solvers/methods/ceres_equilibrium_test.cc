// SPDX-License-Identifier: MIT
// ceres-equilibrium against independent expectations:
//   * its residual is the scaled Riemannian gradient of J_0 (EnergyModel, the shared evaluator),
//     and the Jacobian Ceres sees (through the quaternion manifold) is the derivative of that
//     residual: central differences along random directions, perturbed with Retract;
//   * on every example scene it reaches the residual 1e-10 and the equilibrium of ceres-energy;
//   * Newton-like convergence: superlinear residual decrease, and an iteration count that does
//     not grow with the number of elements.
#include "solvers/methods/ceres_equilibrium.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "models/energy_model.h"
#include "models/scene/scene_reader.h"
#include "solvers/measure/force_residual.h"
#include "solvers/methods/equilibrium_ceres_problem.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

using Case = NamedScene;

// Every joint type, law, support, load and kinematics (tests/test_scenes.h).
std::vector<Case> Cases() { return CoverageScenes(); }

// Residual and Jacobian (CRS, Ceres' tangent columns) that Ceres sees at x.
struct CeresEvaluation {
  VecX residual;
  Eigen::MatrixXd jacobian;
};

CeresEvaluation EvaluateWithCeres(const Problem& p, const VecX& x_at) {
  VecX x = x_at;
  EquilibriumCeresProblem eq(p, &x);
  std::vector<double> r;
  ceres::CRSMatrix crs;
  EXPECT_TRUE(eq.ceres_problem().Evaluate({}, nullptr, &r, nullptr, &crs));
  CeresEvaluation out{Eigen::Map<VecX>(r.data(), r.size()),
                      Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols)};
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k)
      out.jacobian(i, crs.cols[k]) = crs.values[k];
  return out;
}

// The residual expected from the shared evaluator: the tangent gradient of J_0 divided by
// F_s (forces) or F_s L (moments), block by block.
VecX ScaledGradient(const Problem& p, const VecX& x) {
  VecX g;
  EnergyModel(p).Gradient(x, &g);
  for (const Block& b : p.blocks()) {
    const bool moment = b.kind == BlockKind::kQuaternion || b.kind == BlockKind::kAngle;
    g.segment(b.tangent_offset, b.tangent_size) /=
        p.force_scale() * (moment ? p.length_scale() : 1.0);
  }
  return g;
}

class EquilibriumSystemTest : public ::testing::TestWithParam<Case> {};

TEST_P(EquilibriumSystemTest, ResidualIsTheScaledGradientOfTheEnergy) {
  Problem p(GetParam().scene);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const VecX x = RandomConfiguration(p, 0.2, seed);
    const VecX expected = ScaledGradient(p, x);
    const VecX r = EvaluateWithCeres(p, x).residual;
    ASSERT_EQ(r.size(), p.tangent_size());
    EXPECT_LE((r - expected).lpNorm<Eigen::Infinity>(),
              1e-12 * std::max(1.0, expected.lpNorm<Eigen::Infinity>()))
        << "seed " << seed;
  }
}

TEST_P(EquilibriumSystemTest, JacobianMatchesCentralDifferencesOnTheManifold) {
  Problem p(GetParam().scene);
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  for (unsigned seed = 1; seed <= 2; ++seed) {
    const VecX x = RandomConfiguration(p, 0.2, seed);
    const Eigen::MatrixXd J = EvaluateWithCeres(p, x).jacobian;
    ASSERT_EQ(J.cols(), p.tangent_size());
    for (int trial = 0; trial < 3; ++trial) {
      VecX xi(p.tangent_size()), d(p.tangent_size());
      for (int i = 0; i < xi.size(); ++i) xi[i] = nd(gen);
      for (const Block& b : p.blocks())  // Ceres' quaternion tangent is omega / 2
        d.segment(b.tangent_offset, b.tangent_size) =
            xi.segment(b.tangent_offset, b.tangent_size) *
            (b.kind == BlockKind::kQuaternion ? 0.5 : 1.0);
      const double t = 1e-5;
      VecX xp, xm;
      Retract(p, x, t * xi, &xp);
      Retract(p, x, -t * xi, &xm);
      const VecX R = EvaluateWithCeres(p, x).residual;
      VecX fd = (EvaluateWithCeres(p, xp).residual - EvaluateWithCeres(p, xm).residual) / (2 * t);
      // The Jacobian is the exact tangent stiffness H (models/tangent_model.h), the symmetric
      // Hessian of the pull-back; the derivative of the rows along the retraction differs from
      // it by the connection term: H xi = D R xi + 1/2 R_q x xi_q on each rotation block.
      for (const Block& b : p.blocks())
        if (b.kind == BlockKind::kQuaternion)
          fd.segment<3>(b.tangent_offset) +=
              0.5 *
              Vec3(R.segment<3>(b.tangent_offset)).cross(Vec3(xi.segment<3>(b.tangent_offset)));
      const VecX an = J * d;
      EXPECT_LE((an - fd).norm(), 1e-6 * fd.norm()) << "seed " << seed << " trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllJoints, EquilibriumSystemTest, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

struct Solved {
  VecX x;
  Report report;
};

Solved Solve(const Problem& p, const Solver& solver, const SolverOptions& o, const VecX& x0) {
  Solved s{x0, {}};
  s.report = solver.Solve(p, o, &s.x);
  return s;
}

Solved Solve(const Problem& p, const std::string& solver, const SolverOptions& o) {
  return Solve(p, *MakeSolver(solver), o, p.x_ref());
}

SolverOptions Tolerance(double tol, bool trajectory = false) {
  SolverOptions o;
  o.tolerance = tol;
  o.record_trajectory = trajectory;
  return o;
}

std::string Trajectory(const Report& r) {
  std::string s;
  char buf[32];
  for (double v : r.residual_trajectory) {
    std::snprintf(buf, sizeof buf, " %.2e", v);
    s += buf;
  }
  return s;
}

// The rounding floor of the shared residual: positions of order L rounded to eps L give strain
// errors eps L / h, forces eps (EA / h) L, divided by F_s. Measured maxima of the residual at
// the discrete solution: 1.0e-10 .. 1.8e-10 (two_link_pivot.yaml, estimate 1.4e-10), 1.0e-10 ..
// 1.7e-10 (cylindrical.yaml, 2.0e-10), 1.0e-9 .. 1.2e-9 (two-link pivot at N = 256, 1.1e-9).
double RoundingFloor(const Problem& p) {
  double k = 0;
  for (const Term& t : p.terms())
    if (t.kind == TermKind::kElement) k = std::max(k, t.data.C.maxCoeff() / t.data.h);
  return 2.2e-16 * k * p.length_scale() / p.force_scale();
}

// 1e-10, or three times the rounding floor where 1e-10 is below it.
double AttainableTolerance(const Problem& p) { return std::max(1e-10, 3 * RoundingFloor(p)); }

TEST(CeresEquilibrium, ExampleScenesAgreeWithCeresEnergy) {
  const std::vector<std::string> files = ExampleScenes();
  ASSERT_GE(files.size(), 4u);
  for (const std::string& file : files) {
    Problem p(ReadSceneFile(file));
    const double tol = AttainableTolerance(p);
    const Solved eq = Solve(p, "ceres-equilibrium", Tolerance(tol, true));
    const Solved en = Solve(p, "ceres-energy", Tolerance(1e-9));
    std::printf("[%s] tolerance %.1e\n  equilibrium: %s\n    %s\n    residuals:%s\n  energy: %s\n",
                p.scene().name.c_str(), tol, eq.report.BriefReport().c_str(),
                eq.report.message.c_str(), Trajectory(eq.report).c_str(),
                en.report.BriefReport().c_str());
    ASSERT_TRUE(eq.report.converged()) << file << "\n" << eq.report.FullReport();
    ASSERT_TRUE(en.report.converged()) << file << "\n" << en.report.FullReport();
    const auto f_eq = NodeFrames(p, eq.x), f_en = NodeFrames(p, en.x);
    for (size_t b = 0; b < f_eq.size(); ++b)
      EXPECT_LE((f_eq[b].back().r_W - f_en[b].back().r_W).norm(), 1e-6) << file << " beam " << b;
    for (const Block& b : p.blocks()) {
      if (b.kind == BlockKind::kAngle || b.kind == BlockKind::kSlide) {
        EXPECT_NEAR(eq.x[b.offset], en.x[b.offset], 1e-6) << file;
      }
    }
  }
}

// The stop (33) of data/scenes/prismatic_stop.yaml is active: F / kappa = 0.02 > B = 0.01, so
// the slide rests on B and the stop carries the reaction F - kappa B = 0.5 (KKT), for the
// Newton phase and for Ceres' trust region alone (its active-set passes).
TEST(CeresEquilibrium, ActiveStopHoldsTheSlideOnTheBound) {
  Problem p(ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/prismatic_stop.yaml"));
  for (bool newton : {true, false}) {
    const Solved s =
        Solve(p, CeresEquilibriumSolver(newton), Tolerance(AttainableTolerance(p)), p.x_ref());
    std::printf("[prismatic stop, newton phase %d] %s\n  %s\n", int(newton),
                s.report.BriefReport().c_str(), s.report.message.c_str());
    ASSERT_TRUE(s.report.converged()) << s.report.FullReport();
    const Block& slide = p.blocks()[p.joint_layout(0).coord_blocks[0]];
    EXPECT_EQ(s.x[slide.offset], 0.01);
    VecX g;
    EnergyModel(p).Gradient(s.x, &g);
    // dJ_0/d delta, F. A state certified to a displacement of r (solvers/measure/convergence.h) has
    // its forces right to r times the largest eigenvalue of the stiffness, at most the row sums
    // of the assembled stretch, 4 EA / h (Gershgorin) with EA = 1e4 and L / h = 16 per L: 6.4e5.
    EXPECT_NEAR(g[slide.tangent_offset], 50.0 * 0.01 - 1.0, 6.4e5 * s.report.residual + 1e-12);
    EXPECT_NEAR(NodeFrames(p, s.x)[1].back().r_W.x(), 2.0 + 2.0 / 1e4 + 0.01, 1e-9);
  }
}

// Newton-like convergence on the two-link pivot scene, from the stress-free state.
TEST(CeresEquilibrium, ConvergesQuadraticallyOnTheTwoLinkPivot) {
  Problem p(ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml"));
  const Solved s = Solve(p, "ceres-equilibrium", Tolerance(AttainableTolerance(p), true));
  std::printf("[two-link pivot] %s\n  %s\n  residuals:%s\n", s.report.BriefReport().c_str(),
              s.report.message.c_str(), Trajectory(s.report).c_str());
  ASSERT_TRUE(s.report.converged()) << s.report.FullReport();
  // newton-rtr's globalisation steps (4 on this scene with the chord retraction, 50 with the
  // additive one), then a few Newton steps.
  EXPECT_LE(s.report.iterations, 12);
  // Quadratic convergence in the tail (the Newton correction below 1e-2): r_{k+1} <= C r_k^1.8.
  const std::vector<double>& r = s.report.residual_trajectory;
  int tail = 0;
  for (size_t k = 0; k + 1 < r.size(); ++k) {
    if (!(r[k] < 1e-2) || !(r[k + 1] > 1e-14) || r[k + 1] == r[k]) continue;  // rejections repeat
    EXPECT_LE(r[k + 1], 10 * std::pow(r[k], 1.8)) << Trajectory(s.report);
    ++tail;
  }
  EXPECT_GE(tail, 2) << Trajectory(s.report);
}

// Ceres' trust region alone (the fallback of the Newton phase), started inside Newton's basin
// (the Newton iterate of residual <= 1e-3). It converges, but slowly: it rejects the Newton
// steps that raise the residual through the stiff modes (measured: LM 76 iterations where
// Newton needs 3; dogleg stalls at 1.3e-4 and is not asserted).
TEST(CeresEquilibrium, CeresTrustRegionAloneConvergesFromNearTheSolution) {
  Problem p(ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml"));
  const Solved near = Solve(p, "ceres-equilibrium", Tolerance(1e-3));
  ASSERT_TRUE(near.report.converged());
  const Solved s =
      Solve(p, CeresEquilibriumSolver(false), Tolerance(AttainableTolerance(p), true), near.x);
  std::printf("[two-link pivot, Ceres LM alone from residual %.1e] %s\n  residuals:%s\n",
              near.report.residual, s.report.BriefReport().c_str(), Trajectory(s.report).c_str());
  ASSERT_TRUE(s.report.converged()) << s.report.FullReport();
  EXPECT_LE(s.report.iterations, 200);
}

// Newton's iteration count does not grow with the mesh (the discrete problems approximate one
// continuum problem); N elements per beam, each to its attainable tolerance.
TEST(CeresEquilibrium, IterationCountIndependentOfTheMesh) {
  const Scene scene =
      ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml");
  for (int n : {16, 256}) {
    Problem p(scene, AssemblyOptions{n, 1.0, {}});
    const Solved s = Solve(p, "ceres-equilibrium", Tolerance(AttainableTolerance(p), true));
    std::printf("[two-link pivot N=%d] tolerance %.1e: %s\n  %s\n  residuals:%s\n", n,
                AttainableTolerance(p), s.report.BriefReport().c_str(), s.report.message.c_str(),
                Trajectory(s.report).c_str());
    ASSERT_TRUE(s.report.converged()) << s.report.FullReport();
    // newton-rtr's globalisation (~50 steps, the trust region in a mesh-independent norm)
    // plus a few Newton steps.
    EXPECT_LE(s.report.iterations, 70) << "N = " << n;
  }
}

}  // namespace
}  // namespace jb
