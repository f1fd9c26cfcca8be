// SPDX-License-Identifier: MIT
// The discretised problem, solved by newton-rtr, against the shooting reference
// (bench/cases/reference/shooting.h: an ODE integration that shares no code with the model)
// on the two kinds of scene that no case covered:
//   * a cantilever under a uniform distributed force (lumped trapezoidally at the nodes) with
//     q L^3 / EI = 3 transverse and an axial part: the tip converges to the reference at order
//     2 (the midpoint rule and the trapezoidal lumping are both second order). At q L^3 / EI =
//     1e-4 it matches the closed form of the linear Timoshenko cantilever,
//     w = q L^4 / (8 EI) + q L^2 / (2 GA);
//   * a three-beam chain in 3D: a cylindrical joint (linear law, slide bound 0.5) and a
//     convected prismatic joint, a curved third beam, distributed forces on two beams and tip
//     forces on two: every beam's tip and every joint coordinate converge at order 2.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_scenes.h"
#include "solvers/methods/newton_rtr.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

VecX Solve(const Scene& scene, int elements_per_beam, Problem** out_problem) {
  Scene s = scene;
  for (BeamSpec& b : s.beams) b.elements = elements_per_beam;
  *out_problem = new Problem(s);
  VecX x = (*out_problem)->x_ref();
  const Report r = NewtonRtrSolver().Solve(**out_problem, SolverOptions{}, &x);
  EXPECT_TRUE(r.converged()) << elements_per_beam << "\n" << r.FullReport();
  return x;
}

// max over beams of |tip - reference| / L and over joints of |coordinate - reference|.
double Error(const Scene& scene, const ShootingResult& ref, int n) {
  Problem* p = nullptr;
  const VecX x = Solve(scene, n, &p);
  const std::unique_ptr<Problem> owner(p);
  double e = 0;
  for (size_t b = 0; b < scene.beams.size(); ++b)
    e = std::max(
        e, (TipPosition(*p, x, b) - ref.beams[b].tip_position_W).norm() / scene.TotalLength());
  for (size_t j = 0; j < scene.joints.size(); ++j) {
    const JointSpec& js = scene.joints[j];
    int k = 0;
    if (js.type == "pivot" || js.type == "cylindrical")
      e = std::max(e, std::abs(JointCoordinate(*p, x, j, k++) - ref.joint_angles[j]));
    if (js.type == "prismatic" || js.type == "cylindrical")
      e = std::max(
          e, std::abs(JointCoordinate(*p, x, j, k) - ref.joint_slides[j]) / scene.TotalLength());
  }
  return e;
}

void ExpectSecondOrder(const Scene& scene, double finest_bound) {
  const ShootingResult ref = cases::ShootingExact(scene);
  ASSERT_TRUE(ref.converged) << ref.BriefReport();
  const double e16 = Error(scene, ref, 16), e32 = Error(scene, ref, 32),
               e64 = Error(scene, ref, 64);
  const double order_a = std::log2(e16 / e32), order_b = std::log2(e32 / e64);
  std::printf("[%s] errors %.3e %.3e %.3e, orders %.3f %.3f\n", scene.name.c_str(), e16, e32, e64,
              order_a, order_b);
  EXPECT_NEAR(order_a, 2.0, 0.15);
  EXPECT_NEAR(order_b, 2.0, 0.15);
  EXPECT_LE(e64, finest_bound);
}

Scene DistributedCantilever(double q) {
  Scene s = Chain(1, 16, IsoSection(1e4, 5e3, 1.0, 0.8));
  s.name = "distributed-cantilever";
  s.loads = {Load(LoadType::kDistributedForce, 0, Vec3(0.2 * q, -q, 0))};
  return s;
}

TEST(ShootingAgreement, DistributedLoadConvergesAtOrderTwo) {
  ExpectSecondOrder(DistributedCantilever(3.0), 1e-5);
}

TEST(ShootingAgreement, SmallDistributedLoadIsTheLinearCantilever) {
  const double q = 1e-4, EI = 1.0, GA = 5e3, L = 1.0;
  Scene s = DistributedCantilever(q);
  s.loads = {Load(LoadType::kDistributedForce, 0, Vec3(0, -q, 0))};
  Problem* p = nullptr;
  const VecX x = Solve(s, 64, &p);
  const std::unique_ptr<Problem> owner(p);
  const double w = -TipPosition(*p, x, 0).y();
  const double w_exact = q * std::pow(L, 4) / (8 * EI) + q * L * L / (2 * GA);
  EXPECT_NEAR(w / w_exact, 1.0, 1e-3);
}

// The coverage set's three-beam scene (tests/test_scenes.h), its end moment replaced by a tip
// force: the shooting reference applies dead moments, the model a moment about a fixed axis,
// which differ in 3D.
TEST(ShootingAgreement, ThreeBeamChainConvergesAtOrderTwo) {
  Scene s;
  for (const NamedScene& c : CoverageScenes())
    if (c.name == "ThreeBeamsMixed") s = c.scene;
  ASSERT_EQ(s.beams.size(), 3u);
  s.name = "three-beam-chain";
  for (LoadSpec& l : s.loads)
    if (l.type == LoadType::kTipMoment) l = Load(LoadType::kTipForce, 2, Vec3(0.0, -0.3, 0.4));
  ExpectSecondOrder(s, 1e-5);
}

}  // namespace
}  // namespace jb
