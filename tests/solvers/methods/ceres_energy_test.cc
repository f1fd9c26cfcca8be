// SPDX-License-Identifier: MIT
// ceres-energy against independent solutions: the closed form of nearly rigid links on a pivot
// spring, kappa sin(phi) = F l2 cos(phi) (cosine law) and kappa phi = F l2 cos(phi) (linear
// law); and the shooting solution of the continuum equations (7) for elastic links, at the
// second order of the midpoint rule.
#include <gsl/gsl_roots.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bench/cases/reference/shooting.h"
#include "models/energy_model.h"
#include "solvers/measure/force_residual.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

Scene TwoLinkPivot(double EI, double EA, int elements, PivotLaw law, double F) {
  Scene s = Chain(2, elements, IsoSection(EA, EA, EI, EI));
  s.joints[0] = JointSpec::Pivot(0, 2.0, law);  // director 1 = world z here (test_scenes.h)
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(0, -F, 0))};
  return s;
}

struct Solved {
  VecX x;
  Report report;
};

Solved Solve(const Scene& s, double tol) {
  Problem p(s);
  Solved out{p.x_ref(), {}};
  SolverOptions o;
  o.tolerance = tol;
  out.report = MakeSolver("ceres-energy")->Solve(p, o, &out.x);
  return out;
}

double JointAngle(const Scene& s, const VecX& x) {
  Problem p(s);
  return x[p.blocks()[p.joint_layout(0).coord_blocks[0]].offset];
}

// |phi| solving kappa g(phi) = F l2 cos(phi), g = sin (cosine law) or identity (linear law).
double RigidLinkAngle(PivotLaw law, double kappa, double Fl) {
  double lo = 0, hi = M_PI / 2;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    const double f = kappa * (law == PivotLaw::kCosine ? std::sin(m) : m) - Fl * std::cos(m);
    (f > 0 ? hi : lo) = m;
  }
  return 0.5 * (lo + hi);
}

TEST(CeresEnergy, NearlyRigidLinksMatchTheClosedForm) {
  for (PivotLaw law : {PivotLaw::kCosine, PivotLaw::kLinear}) {
    for (double F : {1.0, 4.0}) {
      // EI = 1e4: the links bend by F l^2 / EI ~ 1e-4, which bounds the agreement.
      const Scene s = TwoLinkPivot(1e4, 1e6, 8, law, F);
      const Solved r = Solve(s, 1e-8);
      ASSERT_TRUE(r.report.converged()) << r.report.FullReport();
      const double phi = JointAngle(s, r.x);
      const double exact = -RigidLinkAngle(law, 2.0, F * 1.0);  // clockwise about +z
      EXPECT_NEAR(phi, exact, 4 * F / 1e4) << "law " << int(law) << " F " << F;
      std::printf("[rigid links law=%d F=%g] phi %.9f closed form %.9f, %d iterations\n", int(law),
                  F, phi, exact, r.report.iterations);
    }
  }
}

// Elastic links (EI = 1): the discrete tip converges to the shooting solution at order 2.
TEST(CeresEnergy, ElasticTwoLinkChainConvergesToShootingAtOrderTwo) {
  const Scene ref = TwoLinkPivot(1.0, 1e4, 8, PivotLaw::kCosine, 1.0);
  const ShootingResult shot = SolveByShooting(ref, ShootingOptions{});
  ASSERT_TRUE(shot.converged) << shot.message;
  double err[2];
  const int meshes[2] = {8, 16};
  for (int i = 0; i < 2; ++i) {
    const Scene s = TwoLinkPivot(1.0, 1e4, meshes[i], PivotLaw::kCosine, 1.0);
    const Solved r = Solve(s, 1e-9);
    ASSERT_TRUE(r.report.converged()) << r.report.FullReport();
    Problem p(s);
    const Vec3 tip = NodeFrames(p, r.x)[1].back().r_W;
    err[i] = (tip - shot.beams[1].tip_position_W).norm();
    std::printf("[elastic two-link N=%d] tip error %.3e, phi %.9f (shooting %.9f), %d it\n",
                meshes[i], err[i], JointAngle(s, r.x), shot.joint_angles[0], r.report.iterations);
  }
  const double order = std::log2(err[0] / err[1]);
  EXPECT_GE(order, 1.8);
  EXPECT_LE(order, 2.3);
  EXPECT_LT(err[1], 1e-3);
}

TEST(CeresEnergy, ReportIsHonest) {
  const Scene s = TwoLinkPivot(1.0, 1e4, 8, PivotLaw::kCosine, 1.0);
  Problem p(s);
  VecX x = p.x_ref();
  SolverOptions o;
  o.tolerance = 1e-9;
  const Report r = MakeSolver("ceres-energy")->Solve(p, o, &x);
  ASSERT_TRUE(r.converged());
  EnergyModel e(p);
  EXPECT_LE(ForceResidual(e, x), o.tolerance);
  EXPECT_DOUBLE_EQ(r.energy, e.Energy(x));
  EXPECT_LT(r.quaternion_drift, 1e-12);
  // An iteration cap too small to converge is reported as such.
  x = p.x_ref();
  o.max_iterations = 2;
  const Report capped = MakeSolver("ceres-energy")->Solve(p, o, &x);
  EXPECT_FALSE(capped.converged());
  EXPECT_GT(capped.residual, o.tolerance);
}

TEST(CeresEnergy, CosinePivotUnderEndMomentIsRejected) {
  Scene s = TwoLinkPivot(1.0, 1e4, 4, PivotLaw::kCosine, 1.0);
  s.loads.push_back(Load(LoadType::kTipMoment, 1, Vec3(0, 0, 1)));
  Problem p(s);
  VecX x = p.x_ref();
  const Report r = MakeSolver("ceres-energy")->Solve(p, SolverOptions{}, &x);
  EXPECT_EQ(r.status, SolverStatus::kInvalidInput);
  EXPECT_NE(r.message.find("cosine"), std::string::npos);
}

// The stop (33): the slide rests on the bound B when F c / kappa > B, else equals F c / kappa;
// the links stretch by F l / EA each.
TEST(CeresEnergy, PrismaticStopInactiveAndActive) {
  for (double B : {0.5, 0.01}) {
    Scene s = Chain(2, 4, IsoSection(1e4, 1e4, 1.0, 1.0));
    s.joints[0] = JointSpec::Prismatic(Vec3::UnitX(), 50.0, B, false);
    s.loads = {Load(LoadType::kTipForce, 1, Vec3(1.0, 0, 0))};
    const Solved r = Solve(s, 1e-9);
    ASSERT_TRUE(r.report.converged()) << r.report.FullReport();
    Problem p(s);
    const double delta = r.x[p.blocks()[p.joint_layout(0).coord_blocks[0]].offset];
    // A residual below 1e-9 bounds the slide's force imbalance by 1e-9 F_s: its error by about
    // 1e-9 F_s / kappa = 2e-11 (times a small factor from the coupling to the links).
    EXPECT_NEAR(delta, std::min(1.0 / 50.0, B), 1e-10);
    const Vec3 tip = NodeFrames(p, r.x)[1].back().r_W;
    EXPECT_NEAR(tip.x(), 2.0 + 2.0 / 1e4 + std::min(1.0 / 50.0, B), 1e-10);
  }
}

}  // namespace
}  // namespace jb
