// SPDX-License-Identifier: MIT
// The shooting reference solver against independent closed forms (docs/design.md, analytic
// cases and references).
#include "bench/cases/reference/shooting.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "bench/cases/elliptic.h"

namespace jb {
namespace {

// A beam along +x with d3 = x, d1 = y, d2 = z (explicit `normal`, independent of DefaultNormal):
// bending about d2 stays in the xy-plane.
Mat3 AlongX() { return FrameFromDirectionNormal(Vec3::UnitX(), Vec3::UnitY()); }

BeamSpec Beam(const std::string& id, double length, double EA, double GA, double EI, double GJ) {
  BeamSpec b;
  b.id = id;
  b.length = length;
  b.elements = 1;
  b.section.EA = EA;
  b.section.GA1 = b.section.GA2 = GA;
  b.section.EI1 = b.section.EI2 = EI;
  b.section.GJ = GJ;
  return b;
}

LoadSpec Load(LoadType type, int beam, const Vec3& value) {
  LoadSpec l;
  l.type = type;
  l.beam = beam;
  l.value_W = value;
  return l;
}

Scene Cantilever(double length, double EA, double GA, double EI) {
  Scene scene;
  scene.name = "cantilever";
  scene.beams.push_back(Beam("b1", length, EA, GA, EI, EI));
  scene.beams[0].rotation = AlongX();
  return scene;
}

// Two links of length 1 along x, clamped, joined by `joint`, tip force on the second.
Scene TwoLinks(const JointSpec& joint, double EA, double GA, double EI, const Vec3& tip_force) {
  Scene scene;
  scene.name = "two-links";
  scene.beams.push_back(Beam("b1", 1.0, EA, GA, EI, EI));
  scene.beams.push_back(Beam("b2", 1.0, EA, GA, EI, EI));
  scene.beams[0].rotation = AlongX();
  scene.joints.push_back(joint);
  scene.loads.push_back(Load(LoadType::kTipForce, 1, tip_force));
  return scene;
}

double RotationAngleError(const Mat3& R, const Mat3& R_exact) {
  return Eigen::AngleAxisd(R_exact.transpose() * R).angle();
}

// Brent's method and the Bisshopp-Drucker evaluation are bench/cases/elliptic.h's.
using cases::BrentRoot;
double Root(const std::function<double(double)>& f, double a, double b) {
  return BrentRoot(f, a, b);
}

// ---------------------------------------------------------------- 1. pure bending

class ShootingPureBending : public ::testing::TestWithParam<double> {};

// A dead tip moment M about d2 = z: n = 0, m = M z everywhere, u2 = M/EI: a circle of radius
// EI/M, exact for any EA, GA. r(l) = (sin(kl), 1 - cos(kl), 0)/k, R(l) = Rot_z(kl) R_ref.
TEST_P(ShootingPureBending, CircleOfRadiusEIOverM) {
  const double l = 1.5, EI = 2.0, Ml_over_EI = GetParam();
  const double M = Ml_over_EI * EI / l, k = M / EI;
  Scene scene = Cantilever(l, 50.0, 30.0, EI);
  scene.loads.push_back(Load(LoadType::kTipMoment, 0, Vec3(0, 0, M)));
  const Vec3 tip_exact(std::sin(k * l) / k, (1 - std::cos(k * l)) / k, 0);
  const Mat3 R_exact = Eigen::AngleAxisd(k * l, Vec3::UnitZ()).toRotationMatrix() * AlongX();

  // From the determinate guess (which is the exact m(0) here) and from a poor guess.
  ShootingResult poor;
  poor.base_moment_W = Vec3(0.1, -0.2, 0.5 * M);
  const ShootingResult* const guesses[] = {nullptr, &poor};
  for (const ShootingResult* guess : guesses) {
    const ShootingResult res = SolveByShooting(scene, ShootingOptions{}, guess);
    ASSERT_TRUE(res.converged) << res.BriefReport();
    const double e_pos = (res.beams[0].tip_position_W - tip_exact).norm();
    const double e_rot = RotationAngleError(res.beams[0].tip_R_W, R_exact);
    EXPECT_LT(e_pos, 1e-9);
    EXPECT_LT(e_rot, 1e-9);
    std::printf("[pure bending Ml/EI=%.4f guess=%s] iterations %d, |dr| %.2e, |dR| %.2e\n",
                Ml_over_EI, guess ? "poor" : "determinate", res.iterations, e_pos, e_rot);
  }
}

INSTANTIATE_TEST_SUITE_P(ShootingQuarterAndFullTurn, ShootingPureBending,
                         ::testing::Values(M_PI / 2, 2 * M_PI));

// ---------------------------------------------------------------- 2. axial force

// n = F d3 constant, v3 = 1 + F/EA: the beam stays straight and stretches by F l / EA.
TEST(ShootingAxial, ExtensionIsFlOverEA) {
  const double l = 2.0, EA = 100.0, F = 3.0;
  Scene scene = Cantilever(l, EA, 40.0, 1.0);
  scene.loads.push_back(Load(LoadType::kTipForce, 0, Vec3(F, 0, 0)));
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const Vec3 tip_exact(l + F * l / EA, 0, 0);
  const double e_pos = (res.beams[0].tip_position_W - tip_exact).norm();
  EXPECT_LT(e_pos, 1e-10);
  EXPECT_LT(RotationAngleError(res.beams[0].tip_R_W, AlongX()), 1e-10);
  std::printf("[axial] iterations %d, |dr| %.2e\n", res.iterations, e_pos);
}

// A distributed axial load f: n(s) = f (l - s), so the tip moves by f l^2 / (2 EA).
TEST(ShootingAxial, DistributedLoadExtensionIsFl2Over2EA) {
  const double l = 2.0, EA = 100.0, f = 3.0;
  Scene scene = Cantilever(l, EA, 40.0, 1.0);
  scene.loads.push_back(Load(LoadType::kDistributedForce, 0, Vec3(f, 0, 0)));
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const double e_pos = (res.beams[0].tip_position_W - Vec3(l + f * l * l / (2 * EA), 0, 0)).norm();
  EXPECT_LT(e_pos, 1e-10);
  EXPECT_LT((res.base_force_W - Vec3(f * l, 0, 0)).norm(), 1e-12);
  std::printf("[distributed axial] iterations %d, |dr| %.2e\n", res.iterations, e_pos);
}

// A tip moment on the inner beam of a rigid joint: the moment jumps there, so beam 1 rolls up
// into a circle and the load-free beam 2 leaves it straight, along R_P(l1) R_PC e3.
TEST(ShootingRigidJoint, InnerTipMomentRollsUpOnlyTheParent) {
  const double l1 = 1.5, l2 = 0.7, EI = 2.0, M = 0.5 * M_PI * EI / l1, k = M / EI;
  Scene scene = Cantilever(l1, 50.0, 30.0, EI);
  scene.beams.push_back(Beam("b2", l2, 50.0, 30.0, EI, EI));
  scene.beams[1].rotation = Eigen::AngleAxisd(0.4, Vec3::UnitY()).toRotationMatrix();  // R_PC
  scene.joints.push_back(JointSpec::Rigid());
  scene.loads.push_back(Load(LoadType::kTipMoment, 0, Vec3(0, 0, M)));
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const Mat3 R_P = Eigen::AngleAxisd(k * l1, Vec3::UnitZ()).toRotationMatrix() * AlongX();
  const Vec3 r_P(std::sin(k * l1) / k, (1 - std::cos(k * l1)) / k, 0);
  const Mat3 R_C = R_P * scene.beams[1].rotation;
  const double e_pos = (res.beams[1].tip_position_W - (r_P + l2 * R_C.col(2))).norm();
  const double e_rot = RotationAngleError(res.beams[1].tip_R_W, R_C);
  EXPECT_LT((res.beams[0].tip_position_W - r_P).norm(), 1e-9);
  EXPECT_LT(e_pos, 1e-9);
  EXPECT_LT(e_rot, 1e-9);
  EXPECT_LT(res.residual, ShootingOptions{}.root_tolerance);
  std::printf("[rigid joint, inner tip moment] |dr| %.2e |dR| %.2e, %d it\n", e_pos, e_rot,
              res.iterations);
}

// ---------------------------------------------------------------- 3. pivot spring

struct PivotCase {
  PivotLaw law;
  double F_l2_over_kappa;
};

class ShootingPivotSpring : public ::testing::TestWithParam<PivotCase> {};

// Nearly rigid links (all stiffnesses 1e9), pivot about d2 = z, tip force (0, -F, 0):
// a . m_C(0) = -F l2 cos(phi) (derivation in shooting.cc), so
//   cosine law: kappa sin(phi) = -F l2 cos(phi), phi = -atan(F l2 / kappa);
//   linear law: kappa phi = -F l2 cos(phi), phi in (-pi/2, 0).
// Finite stiffness: the parent's end turns by about F (l1 + l2) l1 / EI ~ 3e-9 and the child
// bends by F l2^2 / (2 EI) ~ 1e-9, so phi differs from the rigid closed form by ~1e-9.
TEST_P(ShootingPivotSpring, AngleMatchesRigidLinkClosedForm) {
  const PivotCase c = GetParam();
  const double kappa = 1.0, l2 = 1.0, F = c.F_l2_over_kappa * kappa / l2, stiff = 1e9;
  const JointSpec joint = JointSpec::Pivot(1, kappa, c.law);  // about d2 = z
  const Scene scene = TwoLinks(joint, stiff, stiff, stiff, Vec3(0, -F, 0));
  const double phi_exact =
      c.law == PivotLaw::kCosine
          ? -std::atan(F * l2 / kappa)
          : Root([&](double phi) { return kappa * phi + F * l2 * std::cos(phi); }, -M_PI / 2, 0);
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const double e_phi = std::abs(res.joint_angles[0] - phi_exact);
  const Vec3 tip_exact(1 + l2 * std::cos(phi_exact), l2 * std::sin(phi_exact), 0);
  const double e_tip = (res.beams[1].tip_position_W - tip_exact).norm();
  EXPECT_LT(phi_exact, 0.0);
  EXPECT_LT(e_phi, 1e-6);
  EXPECT_LT(e_tip, 1e-6);
  std::printf("[pivot %s F l2/kappa=%.1f] phi %.12f exact %.12f, |dphi| %.2e, |dtip| %.2e, %d it\n",
              c.law == PivotLaw::kCosine ? "cosine" : "linear", c.F_l2_over_kappa,
              res.joint_angles[0], phi_exact, e_phi, e_tip, res.iterations);
}

INSTANTIATE_TEST_SUITE_P(ShootingLaws, ShootingPivotSpring,
                         ::testing::Values(PivotCase{PivotLaw::kCosine, 0.5},
                                           PivotCase{PivotLaw::kCosine, 2.0},
                                           PivotCase{PivotLaw::kLinear, 0.5},
                                           PivotCase{PivotLaw::kLinear, 2.0}));

// Cylindrical joint (35)-(37): pivot about d2 = z and a slide along x, nearly rigid links,
// tip force (Fx, -Fy, 0). The slide carries c . n = Fx: delta = Fx / kappa_slide; the pivot
// carries a . m_C = -l2 (Fy cos phi + Fx sin phi) = kappa sin phi, so
// phi = -atan(l2 Fy / (kappa + l2 Fx)). Finite stiffness: errors ~1e-9 as above.
TEST(ShootingCylindrical, PivotAndSlideTogether) {
  const double kappa = 1.0, kappa_slide = 10.0, l2 = 1.0, stiff = 1e9;
  const Vec3 F(0.8, -1.5, 0);
  for (bool convected : {false, true}) {
    const JointSpec joint = JointSpec::Cylindrical(1, kappa, Vec3::UnitX(), kappa_slide,
                                                   std::numeric_limits<double>::infinity(),
                                                   PivotLaw::kCosine, convected);
    const Scene scene = TwoLinks(joint, stiff, stiff, stiff, F);
    const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
    ASSERT_TRUE(res.converged) << res.BriefReport();
    const double phi = -std::atan(l2 * -F.y() / (kappa + l2 * F.x()));
    const double delta = F.x() / kappa_slide;
    const Vec3 tip(1 + delta + l2 * std::cos(phi), l2 * std::sin(phi), 0);
    const double e_tip = (res.beams[1].tip_position_W - tip).norm();
    EXPECT_LT(std::abs(res.joint_angles[0] - phi), 1e-7);
    EXPECT_LT(std::abs(res.joint_slides[0] - delta), 1e-7);
    EXPECT_LT(e_tip, 1e-7);
    std::printf("[cylindrical convected=%d] |dphi| %.2e |ddelta| %.2e |dtip| %.2e, %d it\n",
                convected, std::abs(res.joint_angles[0] - phi),
                std::abs(res.joint_slides[0] - delta), e_tip, res.iterations);
  }
}

// ---------------------------------------------------------------- 4. prismatic spring

struct SlideCase {
  bool convected;
  double bound;
};

class ShootingPrismatic : public ::testing::TestWithParam<SlideCase> {};

// Axis [1, 0, 0], axial tip force (F, 0, 0): n = F x everywhere, delta = min(F/kappa, B) and
// tip x = l1 + l2 + F l1/EA + F l2/EA + delta, exact for any stiffness.
TEST_P(ShootingPrismatic, SlideIsForceOverKappaOrBound) {
  const SlideCase c = GetParam();
  const double EA = 200.0, kappa = 50.0, F = 4.0;
  const JointSpec joint = JointSpec::Prismatic(Vec3::UnitX(), kappa, c.bound, c.convected);
  const Scene scene = TwoLinks(joint, EA, 80.0, 3.0, Vec3(F, 0, 0));
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const double delta_exact = std::min(F / kappa, c.bound);
  const double x_exact = 2.0 + 2.0 * F / EA + delta_exact;
  const double e_delta = std::abs(res.joint_slides[0] - delta_exact);
  const double e_tip = (res.beams[1].tip_position_W - Vec3(x_exact, 0, 0)).norm();
  EXPECT_LT(e_delta, 1e-10);
  EXPECT_LT(e_tip, 1e-10);
  std::printf("[prismatic convected=%d B=%g] delta %.12f, |ddelta| %.2e, |dtip| %.2e, %d it\n",
              c.convected, c.bound, res.joint_slides[0], e_delta, e_tip, res.iterations);
}

INSTANTIATE_TEST_SUITE_P(
    ShootingAxisAndStop, ShootingPrismatic,
    ::testing::Values(SlideCase{false, std::numeric_limits<double>::infinity()},
                      SlideCase{true, std::numeric_limits<double>::infinity()},
                      SlideCase{false, 0.05}, SlideCase{true, 0.05},
                      // The stop at F/kappa = 0.08: at the threshold, just above, just below.
                      SlideCase{false, 0.08}, SlideCase{false, 0.08 * (1 + 1e-6)},
                      SlideCase{true, 0.08 * (1 - 1e-6)}));

// Pivot support about z, a slide along the first link (axis x), an oblique tip force
// F = (Fx, Fy, 0): the chain turns about the support until both links line up with F (the base
// moment (9) vanishes: n = F and m = 0 on straight links along F). Convected axis: it turns with
// link 1, delta = |F| / kappa along F. Space-fixed axis: delta = Fx / kappa along x, and the
// guide takes the offset's moment (m continuous across the joint, (30)).
TEST(ShootingPrismatic, PivotSupportConvectedVersusSpaceFixedAxis) {
  const double EA = 100.0, kappa = 20.0;
  const Vec3 F(1.2, 0.9, 0);
  const double alpha = std::atan2(F.y(), F.x()), stretch = 1 + F.norm() / EA;
  const Vec3 along_F = F.normalized();
  for (bool convected : {true, false}) {
    const JointSpec joint = JointSpec::Prismatic(
        Vec3::UnitX(), kappa, std::numeric_limits<double>::infinity(), convected);
    Scene scene = TwoLinks(joint, EA, 60.0, 5.0, F);
    scene.support.type = SupportType::kPivot;
    scene.support.axis_W = Vec3::UnitZ();
    const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
    ASSERT_TRUE(res.converged) << res.BriefReport();
    const double delta_exact = convected ? F.norm() / kappa : F.x() / kappa;
    const Vec3 slide_W = delta_exact * (convected ? along_F : Vec3::UnitX());
    const Vec3 tip_exact = 2.0 * stretch * along_F + slide_W;
    const double e_tip = (res.beams[1].tip_position_W - tip_exact).norm();
    EXPECT_LT(std::abs(res.support_angle - alpha), 1e-10);  // about d2 = +z
    EXPECT_LT(std::abs(res.joint_slides[0] - delta_exact), 1e-10);
    EXPECT_LT(e_tip, 1e-10);
    EXPECT_LT(res.base_moment_W.norm(), 1e-10);
    std::printf("[pivot support, slide convected=%d] |dalpha| %.2e |dtip| %.2e, %d it\n", convected,
                std::abs(res.support_angle - alpha), e_tip, res.iterations);
  }
}

// ---------------------------------------------------------------- 5. Bisshopp-Drucker

// Large deflection of an inextensible cantilever under a transverse dead tip load P
// (Bisshopp & Drucker 1945), alpha = P l^2 / EI, tip slope theta0 with 1 + sin(theta0) = 2k^2:
//   sqrt(alpha) = K(k) - F(phi1, k),       sin(phi1) = 1 / (k sqrt(2)),
//   vertical deflection   / l = 1 - 2 (E(k) - E(phi1, k)) / sqrt(alpha),
//   horizontal displacement / l = 1 - sqrt(2 sin(theta0) / alpha).
// GSL's incomplete elliptic integrals take the modulus k (not m = k^2).
struct ElasticaTip {
  double vertical, horizontal, theta0;
};

ElasticaTip BisshoppDrucker(double alpha) {
  const cases::ElasticaTip t = cases::BisshoppDrucker(alpha);
  return {t.deflection, t.shortening, t.theta0};
}

TEST(ShootingElastica, BisshoppDruckerPublishedValues) {
  const ElasticaTip tip = BisshoppDrucker(1.0);
  EXPECT_NEAR(tip.vertical, 0.30172, 1e-4);
  EXPECT_NEAR(tip.horizontal, 0.05643, 1e-4);
}

class ShootingBisshoppDrucker : public ::testing::TestWithParam<double> {};

TEST_P(ShootingBisshoppDrucker, TipMatchesEllipticIntegrals) {
  const double alpha = GetParam(), l = 1.0, EI = 1.0, P = alpha * EI / (l * l);
  Scene scene = Cantilever(l, 1e9, 1e9, EI);
  scene.loads.push_back(Load(LoadType::kTipForce, 0, Vec3(0, -P, 0)));
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(res.converged) << res.BriefReport();
  const ElasticaTip exact = BisshoppDrucker(alpha);
  const Vec3& r = res.beams[0].tip_position_W;
  const Vec3 d3 = res.beams[0].tip_R_W.col(2);
  const double e_v = std::abs(-r.y() / l - exact.vertical);
  const double e_h = std::abs((l - r.x()) / l - exact.horizontal);
  const double e_theta = std::abs(std::atan2(-d3.y(), d3.x()) - exact.theta0);
  // Extensibility and shear (EA = GA = 1e9) change the tip by O(P l / EA) = O(alpha 1e-9).
  EXPECT_LT(e_v, 1e-7);
  EXPECT_LT(e_h, 1e-7);
  EXPECT_LT(e_theta, 1e-7);
  EXPECT_LT(std::abs(r.z()), 1e-12);
  if (alpha == 1.0) {
    EXPECT_NEAR(-r.y() / l, 0.30172, 1e-4);
    EXPECT_NEAR((l - r.x()) / l, 0.05643, 1e-4);
  }
  std::printf(
      "[Bisshopp-Drucker alpha=%g] v %.10f (exact %.10f) h %.10f (exact %.10f), "
      "errors %.2e %.2e %.2e, %d it\n",
      alpha, -r.y() / l, exact.vertical, (l - r.x()) / l, exact.horizontal, e_v, e_h, e_theta,
      res.iterations);
}

INSTANTIATE_TEST_SUITE_P(ShootingLoads, ShootingBisshoppDrucker, ::testing::Values(1.0, 5.0));

// ---------------------------------------------------------------- options and continuation

TEST(ShootingOptionsTest, RejectsBadValues) {
  std::string error;
  ShootingOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.continuation_steps = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_FALSE(error.empty());
  Scene scene = Cantilever(1.0, 1.0, 1.0, 1.0);
  const ShootingResult res = SolveByShooting(scene, o);
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.message.find("continuation_steps"), std::string::npos);
}

TEST(ShootingOptionsTest, RejectsPivotSupportAxisOffTheDirectors) {
  Scene scene = Cantilever(1.0, 10.0, 10.0, 1.0);
  scene.support.type = SupportType::kPivot;
  scene.support.axis_W = Vec3(0, 1, 1).normalized();
  const ShootingResult res = SolveByShooting(scene, ShootingOptions{});
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.message.find("pivot support"), std::string::npos);
}

// Continuation reaches the same Bisshopp-Drucker state at alpha = 5 in load steps.
TEST(ShootingContinuation, SameStateInLoadSteps) {
  Scene scene = Cantilever(1.0, 1e9, 1e9, 1.0);
  scene.loads.push_back(Load(LoadType::kTipForce, 0, Vec3(0, -5.0, 0)));
  ShootingOptions options;
  options.continuation_steps = 4;
  const ShootingResult stepped = SolveByShooting(scene, options);
  const ShootingResult direct = SolveByShooting(scene, ShootingOptions{});
  ASSERT_TRUE(stepped.converged) << stepped.BriefReport();
  ASSERT_TRUE(direct.converged) << direct.BriefReport();
  EXPECT_LT((stepped.beams[0].tip_position_W - direct.beams[0].tip_position_W).norm(), 1e-10);
}

}  // namespace
}  // namespace jb
