// SPDX-License-Identifier: MIT
// Case-specific checks of the analytic cases whose exact solution is the shooting reference or
// a closed form (bench/cases/*_case.cc): the reference of each case's own scene against the
// closed form it cites (stiff links, inextensible beam), the 45-degree bend against the
// published tip positions, and the prismatic stop's exact values from a solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/elliptic.h"
#include "bench/cases/reference/shooting.h"
#include "models/energy_model.h"
#include "models/scene/scene_reader.h"
#include "solvers/measure/force_residual.h"
#include "solvers/solver.h"
#include "solvers/stops/slide_stops.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

Scene CaseScene(const std::string& name, int elements = 1) {
  const auto c = MakeCase(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? c->BuildScene(elements) : Scene{};
}

// Every beam's stiffnesses set to `stiff`: the rigid-link limit of the scene; with
// `keep_bending` only EA and GA: the inextensible, unshearable limit.
Scene Stiffened(Scene scene, double stiff, bool keep_bending = false) {
  for (BeamSpec& b : scene.beams) {
    Section& s = b.section;
    s.EA = s.GA1 = s.GA2 = stiff;
    if (!keep_bending) s.EI1 = s.EI2 = s.GJ = stiff;
  }
  return scene;
}

ShootingResult Shoot(const Scene& scene) {
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  EXPECT_TRUE(res.converged) << res.BriefReport();
  return res;
}

// ---------------------------------------------------------------- Bisshopp-Drucker

TEST(ClosedFormCases, EllipticHeaderGivesPublishedBisshoppDruckerValues) {
  const cases::ElasticaTip tip = cases::BisshoppDrucker(1.0);
  EXPECT_NEAR(tip.deflection, 0.30172, 1e-4);  // Bisshopp & Drucker (1945), alpha = 1
  EXPECT_NEAR(tip.shortening, 0.05643, 1e-4);
}

class CantileverTipLoad : public ::testing::TestWithParam<std::string> {};

// The case's scene (tip force -P e_y on a beam along x): with EA = GA = EI = 1e9 the shooting
// tip is the elliptic-integral tip to 1e-7; with the case's EA = GA = 1e4 EI / l^2 it differs
// by O(alpha EI / (EA l^2)) ~ 1e-4, as large as the midpoint error at N = 32 (6.5e-5): hence the
// case measures against the shooting of its own scene.
TEST_P(CantileverTipLoad, ShootingOfTheCaseSceneMatchesEllipticIntegrals) {
  const Scene scene = CaseScene(GetParam());
  const double l = scene.beams[0].length, EI = scene.beams[0].section.EI1;
  const double EA = scene.beams[0].section.EA, P = -scene.loads[0].value_W.y();
  const cases::ElasticaTip exact = cases::BisshoppDrucker(P * l * l / EI);
  const Vec3 tip_exact(l * (1 - exact.shortening), -l * exact.deflection, 0);

  const ShootingResult stiff = Shoot(Stiffened(scene, 1e9 * EI / (l * l), true));
  const double e_stiff = (stiff.beams[0].tip_position_W - tip_exact).norm() / l;
  const Vec3 d3 = stiff.beams[0].tip_R_W.col(2);
  EXPECT_LT(e_stiff, 1e-7);
  EXPECT_NEAR(std::atan2(-d3.y(), d3.x()), exact.theta0, 1e-7);

  const ShootingResult elastic = Shoot(scene);
  const double e_elastic = (elastic.beams[0].tip_position_W - tip_exact).norm() / l;
  EXPECT_LT(e_elastic, 5 * P / EA);
  std::printf("[%s] closed-form tip (%.8f, %.8f); shooting |dr|/l: stiff %.2e, case scene %.2e\n",
              GetParam().c_str(), tip_exact.x(), tip_exact.y(), e_stiff, e_elastic);
}

INSTANTIATE_TEST_SUITE_P(ClosedFormCases, CantileverTipLoad,
                         ::testing::Values("cantilever-tip-load-1", "cantilever-tip-load-5"));

// ---------------------------------------------------------------- pivot springs

class RigidLinksPivot : public ::testing::TestWithParam<std::string> {};

// Stiff links: phi solves kappa sin(phi) = -F l2 cos(phi) (cosine law) or kappa phi =
// -F l2 cos(phi) (linear law), phi < 0 about +z. The case's elastic links (EI = 10) move phi
// by O(F l2^2 / EI) away from it.
TEST_P(RigidLinksPivot, StiffLinksShootingAngleIsTheClosedForm) {
  const Scene scene = CaseScene(GetParam());
  const JointSpec& j = scene.joints[0];
  ASSERT_EQ(j.Director("axis"), 0);
  const double l2 = scene.beams[1].length, F = -scene.loads[0].value_W.y();
  const double kappa = j.Number("kappa");
  const double phi_exact =
      j.Law() == PivotLaw::kCosine
          ? -std::atan(F * l2 / kappa)
          : cases::BrentRoot([&](double p) { return kappa * p + F * l2 * std::cos(p); }, -M_PI / 2,
                             0);
  const ShootingResult stiff = Shoot(Stiffened(scene, 1e9));
  EXPECT_LT(std::abs(stiff.joint_angles[0] - phi_exact), 1e-6);
  const ShootingResult elastic = Shoot(scene);
  EXPECT_LT(elastic.joint_angles[0], 0.0);
  std::printf("[%s] rigid closed form phi %.10f, stiff shooting %.10f, elastic (case) %.10f\n",
              GetParam().c_str(), phi_exact, stiff.joint_angles[0], elastic.joint_angles[0]);
}

INSTANTIATE_TEST_SUITE_P(ClosedFormCases, RigidLinksPivot,
                         ::testing::Values("rigid-links-pivot-cosine", "rigid-links-pivot-linear"));

// The end-moment case's closed form (two arcs of curvature M/EI, kink M/kappa) against the
// shooting of the same scene (a dead moment; in the plane it is the scene's conservative one).
TEST(ClosedFormCases, PivotSpringEndMomentShootingIsTwoArcsAndAKink) {
  const Scene scene = CaseScene("pivot-spring-end-moment");
  const double M = scene.loads[0].value_W.z(), kappa = scene.joints[0].Number("kappa");
  const double k = M / scene.beams[0].section.EI1, l1 = scene.beams[0].length;
  const double l2 = scene.beams[1].length, t0 = k * l1 + M / kappa;
  const Vec3 r1(std::sin(k * l1) / k, (1 - std::cos(k * l1)) / k, 0);
  const Vec3 tip =
      r1 + Vec3(std::sin(t0 + k * l2) - std::sin(t0), std::cos(t0) - std::cos(t0 + k * l2), 0) / k;
  const ShootingResult res = Shoot(scene);
  EXPECT_NEAR(res.joint_angles[0], M / kappa, 1e-10);
  EXPECT_LT((res.beams[0].tip_position_W - r1).norm(), 1e-9);
  EXPECT_LT((res.beams[1].tip_position_W - tip).norm(), 1e-9);
}

// Cylindrical joint with stiff links: the slide carries c . F (c = e_x, the parent stays
// straight) and the pivot kappa sin(phi) = l2 (F_y cos(phi) - F_x sin(phi)).
TEST(ClosedFormCases, CylindricalJointStiffLinksShootingIsTheClosedForm) {
  const Scene scene = CaseScene("cylindrical-joint");
  const JointSpec& j = scene.joints[0];
  const Vec3 F = scene.loads[0].value_W;
  const double l2 = scene.beams[1].length;
  const double phi = std::atan2(l2 * F.y(), j.Number("kappa") + l2 * F.x());
  const double delta = F.dot(j.Vector("slide_axis")) / j.Number("kappa_slide");
  const ShootingResult stiff = Shoot(Stiffened(scene, 1e9));
  EXPECT_LT(std::abs(stiff.joint_angles[0] - phi), 1e-6);
  EXPECT_LT(std::abs(stiff.joint_slides[0] - delta), 1e-6);
  EXPECT_LT(delta, j.Number("bound"));
}

// ---------------------------------------------------------------- prismatic stop

struct SlideExpectation {
  std::string name;
  double delta;  // min(F / kappa_slide, B): 1 / 50 or the stop 0.01
  bool at_bound;
};

class PrismaticStop : public ::testing::TestWithParam<SlideExpectation> {};

// A solve at N = 4 gives delta = min(F/kappa, B) and tip x = l1 + l2 + F (l1 + l2)/EA + delta
// to rounding, the slide on its stop exactly when B < F/kappa; the shooting agrees.
TEST_P(PrismaticStop, SolvedSlideAndTipAreExact) {
  const SlideExpectation e = GetParam();
  const Scene scene = CaseScene(e.name, 4);
  const double F = scene.loads[0].value_W.x(), EA = scene.beams[0].section.EA;
  const double L = scene.TotalLength();
  const JointSpec& j = scene.joints[0];
  ASSERT_DOUBLE_EQ(std::min(F / j.Number("kappa"), j.Number("bound")), e.delta);
  Problem problem(scene);
  VecX x = problem.x_ref();
  SolverOptions o;
  o.tolerance = 1e-11;
  const Report r = MakeSolver("ceres-energy")->Solve(problem, o, &x);
  ASSERT_TRUE(r.converged()) << r.FullReport();
  const double delta = JointCoordinate(problem, x, 0, 0);
  const Block& slide = problem.blocks()[problem.joint_layout(0).coord_blocks[0]];
  EXPECT_NEAR(delta, e.delta, 1e-12);
  EXPECT_EQ(AtBound(slide, delta), e.at_bound);
  EXPECT_LT((TipPosition(problem, x, 1) - Vec3(L + F * L / EA + e.delta, 0, 0)).norm(), 1e-11);
  const ShootingResult res = Shoot(scene);
  EXPECT_NEAR(res.joint_slides[0], e.delta, 1e-11);
}

INSTANTIATE_TEST_SUITE_P(ClosedFormCases, PrismaticStop,
                         ::testing::Values(SlideExpectation{"prismatic-stop-inactive", 0.02, false},
                                           SlideExpectation{"prismatic-stop-active", 0.01, true}),
                         [](const auto& info) {
                           return std::string(info.param.at_bound ? "Active" : "Inactive");
                         });

// ---------------------------------------------------------------- 45-degree bend

struct PublishedTip {
  double P;
  Vec3 tip;          // published frame: the bend starts tangent to y and turns towards +x
  double tolerance;  // on |dr| / |r|
  const char* source;
};

class CurvedCantilever : public ::testing::TestWithParam<PublishedTip> {};

// The case's frame starts the bend tangent to x towards +y (centre (0, R, 0)); the published
// tables start it tangent to y towards +x, the mirror image in the plane x = y, which maps the
// equilibrium of this isotropic section to the mirrored one: compare (y, x, z).
// Simo & Vu-Quoc (1986, 8 elements) agree to 0.25 %; Bathe & Bolourchi (1979, 8 solid elements)
// to 0.35 % at P = 600 but 1.1 % at P = 300, so they are held to 1.5 % there.
TEST_P(CurvedCantilever, ShootingMatchesPublishedTipPosition) {
  const PublishedTip pub = GetParam();
  const Scene scene = CaseScene("curved-cantilever-45-" + std::to_string(int(pub.P)));
  ASSERT_DOUBLE_EQ(scene.loads[0].value_W.z(), pub.P);
  const ShootingResult res = Shoot(scene);
  const Vec3& r = res.beams[0].tip_position_W;
  const Vec3 mirrored(r.y(), r.x(), r.z());
  const double rel = (mirrored - pub.tip).norm() / pub.tip.norm();
  EXPECT_LT(rel, pub.tolerance);
  std::printf(
      "[45-degree bend P=%g] shooting (%.4f, %.4f, %.4f) mirrored; %s (%.2f, %.2f, %.2f): "
      "%.2f %%\n",
      pub.P, mirrored.x(), mirrored.y(), mirrored.z(), pub.source, pub.tip.x(), pub.tip.y(),
      pub.tip.z(), 100 * rel);
}

INSTANTIATE_TEST_SUITE_P(
    ClosedFormCases, CurvedCantilever,
    ::testing::Values(PublishedTip{300, Vec3(22.33, 58.84, 40.08), 5e-3, "Simo & Vu-Quoc"},
                      PublishedTip{450, Vec3(18.62, 52.32, 48.39), 5e-3, "Simo & Vu-Quoc"},
                      PublishedTip{600, Vec3(15.79, 47.23, 53.37), 5e-3, "Simo & Vu-Quoc"},
                      PublishedTip{300, Vec3(22.5, 59.2, 39.5), 1.5e-2, "Bathe & Bolourchi"},
                      PublishedTip{600, Vec3(15.9, 47.2, 53.4), 5e-3, "Bathe & Bolourchi"}));

// The reference geometry of the case: under a vanishing load the tip is the arc's end
// (R sin 45, R (1 - cos 45), 0) and its tangent is (cos 45, sin 45, 0).
TEST(ClosedFormCases, CurvedCantileverReferenceArcTurnsTowardsPlusY) {
  const Scene scene = CaseScene("curved-cantilever-45-300");
  ShootingOptions o;
  o.load_factor = 1e-12;
  const ShootingResult res = SolveByShooting(scene, o);
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const double R = 1 / scene.beams[0].section.curvature0.x(), c = M_SQRT1_2;
  EXPECT_LT((res.beams[0].tip_position_W - Vec3(R * c, R * (1 - c), 0)).norm(), 1e-8);
  EXPECT_LT((res.beams[0].tip_R_W.col(2) - Vec3(c, c, 0)).norm(), 1e-10);
}

}  // namespace
}  // namespace jb

namespace jb {
namespace {

// The race's two-link-pivot case is the example scene file: the same energy at the same
// perturbed states (N = 32 per beam, the file's mesh), and its shooting tip is the tip of a
// fine newton-rtr solve of the file (N = 512 per beam, midpoint rule: error ~ 1e-6).
TEST(TwoLinkPivotCase, IsTheExampleSceneFile) {
  const Scene file = ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/two_link_pivot.yaml");
  const Problem from_file(file), from_case(CaseScene("two-link-pivot", 32));
  ASSERT_EQ(from_file.num_parameters(), from_case.num_parameters());
  const EnergyModel e_file(from_file), e_case(from_case);
  for (unsigned seed : {1u, 2u}) {
    const VecX x = testing::RandomConfiguration(from_file, 0.2, seed);
    EXPECT_NEAR(e_file.Energy(x), e_case.Energy(x), 1e-12 * (1 + std::abs(e_file.Energy(x))));
  }
  const ShootingResult exact = Shoot(CaseScene("two-link-pivot"));
  const Problem fine(file, {512});
  VecX x = fine.x_ref();
  ASSERT_TRUE(MakeSolver("newton-rtr")->Solve(fine, SolverOptions{}, &x).converged());
  EXPECT_LE((TipPosition(fine, x, 1) - exact.beams[1].tip_position_W).norm() / 2.0, 1e-5);
}

}  // namespace
}  // namespace jb
