// SPDX-License-Identifier: MIT
// The universal (Cardan) joint (models/joints/universal_joint.cc), registered through the
// joint type registry alone:
//   * kinematics: the child frame equals R_P Rot(e_i, phi1) Rot(e_j, phi2) R_PC computed with
//     Eigen's AngleAxis, positions continuous;
//   * the law of each angle (cosine, linear, one word or a pair);
//   * PotentialGradient and PullBack against central differences, and the sum-of-squares form;
//   * the assembled problem: the analytic tangent gradient equals automatic differentiation of
//     the potential, its Hessian central differences;
//   * a rigid-like link on two different springs under a tip force: the solved angles are the
//     root of the 2 x 2 rigid-link equilibrium Q1'(phi1) = a1 . m, Q2'(phi2) = a2 . m, with every
//     solver and at every mesh (no discretisation error in the joint angles of stiff links);
//   * the shooting reference crosses the joint through its model: it agrees with the shooting of
//     the joint written as two pivots in series and, for stiff links, with the rigid-link root;
//   * the scene keys and their messages, the outputs' state and drawing hints.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

#include "bench/cases/reference/shooting.h"
#include "bench/harness/joint_state.h"
#include "models/energy_model.h"
#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "models/tangent_model.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

JointSpec Universal(int i, int j, double K1, double K2, const std::string& law1,
                    const std::string& law2) {
  return MakeJointSpec("universal", {{"axes", std::vector<int>{i, j}},
                                     {"kappa", std::vector<double>{K1, K2}},
                                     {"law", std::vector<std::string>{law1, law2}}});
}

Mat3 Rot(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

Quat RandomRotation(std::mt19937& gen) {
  std::normal_distribution<double> n;
  return Quat(n(gen), n(gen), n(gen), n(gen)).normalized();
}

void Put(const Quat& q, double* a) {
  a[0] = q.w();
  a[1] = q.x();
  a[2] = q.y();
  a[3] = q.z();
}

// q <- exp(omega) q.
Quat Turned(const Vec3& omega, const Quat& q) {
  const double t = omega.norm();
  return (t == 0 ? Quat::Identity() : Quat(Eigen::AngleAxisd(t, omega / t))) * q;
}

TEST(UniversalJoint, ChildFrameIsTheClosedForm) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  const int pairs[3][2] = {{0, 1}, {2, 0}, {1, 2}};
  for (const auto& ij : pairs) {
    const Quat q_P_ref = RandomRotation(gen);
    const Mat3 R_PC = RandomRotation(gen).toRotationMatrix();  // unrestricted
    const auto joint =
        MakeJointModel(Universal(ij[0] + 1, ij[1] + 1, 1, 2, "cosine", "linear"), q_P_ref, R_PC);
    ASSERT_EQ(joint->NumCoordinates(), 2);
    EXPECT_EQ(joint->CoordinateName(0), "angle1");
    EXPECT_EQ(joint->CoordinateName(1), "angle2");
    for (int trial = 0; trial < 5; ++trial) {
      const Quat q_P = RandomRotation(gen);
      const double r_P[3] = {u(gen), u(gen), u(gen)}, c[2] = {u(gen), u(gen)};
      double qP[4], r_C[3], q_C[4];
      Put(q_P, qP);
      joint->ChildFrame(r_P, qP, c, r_C, q_C);
      const Mat3 R_P = q_P.toRotationMatrix();
      const Mat3 expected = R_P * Rot(ij[0], c[0]) * Rot(ij[1], c[1]) * R_PC;
      const Mat3 R_C = Quat(q_C[0], q_C[1], q_C[2], q_C[3]).toRotationMatrix();
      EXPECT_LT((R_C - expected).norm(), 1e-14);
      EXPECT_EQ(Vec3(r_C[0], r_C[1], r_C[2]), Vec3(r_P[0], r_P[1], r_P[2]));
      // The drawn axes: a1 = R_P e_i, a2 = R_P Rot(e_i, phi1) e_j, normal to each other.
      const auto axes = joint->DrawAxes(qP, c);
      ASSERT_EQ(axes.size(), 2u);
      EXPECT_LT((axes[0] - R_P.col(ij[0])).norm(), 1e-14);
      EXPECT_LT((axes[1] - R_P * Rot(ij[0], c[0]).col(ij[1])).norm(), 1e-14);
      EXPECT_LT(std::abs(axes[0].dot(axes[1])), 1e-14);
    }
    // At zero angles and the reference frame: the child's reference frame.
    double qP[4], r_C[3], q_C[4];
    const double zero[2] = {0, 0}, r0[3] = {0, 0, 0};
    Put(q_P_ref, qP);
    joint->ChildFrame(r0, qP, zero, r_C, q_C);
    EXPECT_LT((Quat(q_C[0], q_C[1], q_C[2], q_C[3]).toRotationMatrix() -
               q_P_ref.toRotationMatrix() * R_PC)
                  .norm(),
              1e-14);
  }
}

TEST(UniversalJoint, EachAngleHasItsOwnLaw) {
  const double K1 = 1.5, K2 = 0.4, p1 = 0.7, p2 = -1.9, c[2] = {p1, p2};
  const double q[4] = {1, 0, 0, 0};
  const TransmittedLoad none;
  const auto energy = [&](const std::string& a, const std::string& b) {
    return MakeJointModel(Universal(3, 1, K1, K2, a, b), Quat::Identity(), Mat3::Identity())
        ->Potential(q, c, none);
  };
  EXPECT_NEAR(energy("cosine", "cosine"), K1 * (1 - std::cos(p1)) + K2 * (1 - std::cos(p2)), 1e-15);
  EXPECT_NEAR(energy("linear", "linear"), 0.5 * K1 * p1 * p1 + 0.5 * K2 * p2 * p2, 1e-15);
  EXPECT_NEAR(energy("linear", "cosine"), 0.5 * K1 * p1 * p1 + K2 * (1 - std::cos(p2)), 1e-15);
  // One word for both angles; the default law is cosine; kappa 0 is a free angle.
  const JointSpec one = MakeJointSpec(
      "universal",
      {{"axes", std::vector<int>{1, 2}}, {"kappa", std::vector<double>{1, 0}}, {"law", "linear"}});
  EXPECT_EQ(one.Words("law"), (std::vector<std::string>{"linear", "linear"}));
  const JointSpec dflt = MakeJointSpec(
      "universal", {{"axes", std::vector<int>{1, 2}}, {"kappa", std::vector<int>{1, 2}}});
  EXPECT_EQ(dflt.Words("law"), (std::vector<std::string>{"cosine", "cosine"}));
  EXPECT_NEAR(MakeJointModel(one, Quat::Identity(), Mat3::Identity())->Potential(q, c, none),
              0.5 * p1 * p1, 1e-15);
}

// PotentialGradient and PullBack against central differences at random states, with a
// transmitted moment (its work couples the angles: a2 turns with phi1).
TEST(UniversalJoint, GradientsAndPullBackMatchCentralDifferences) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  TransmittedLoad load;
  load.n_W = Vec3(0.3, -0.2, 0.5);
  load.M_W = Vec3(0.7, -0.4, 0.9);
  const double h = 1e-6;
  for (const char* law : {"cosine", "linear"}) {
    const auto joint = MakeJointModel(Universal(2, 3, 1.3, 0.6, law, "linear"), RandomRotation(gen),
                                      RandomRotation(gen).toRotationMatrix());
    for (int trial = 0; trial < 4; ++trial) {
      const Quat q_P = RandomRotation(gen);
      double qP[4], c[2] = {u(gen), u(gen)}, g_w[3], g_c[2];
      Put(q_P, qP);
      const double E = joint->PotentialGradient(qP, c, load, g_w, g_c);
      EXPECT_NEAR(E, joint->Potential(qP, c, load), 1e-15);
      for (int k = 0; k < 2; ++k) {
        double cp[2] = {c[0], c[1]}, cm[2] = {c[0], c[1]};
        cp[k] += h;
        cm[k] -= h;
        const double fd =
            (joint->Potential(qP, cp, load) - joint->Potential(qP, cm, load)) / (2 * h);
        EXPECT_NEAR(g_c[k], fd, 1e-8) << law << " coordinate " << k;
      }
      for (int a = 0; a < 3; ++a) {
        double qp[4], qm[4];
        Put(Turned(h * Vec3::Unit(a), q_P), qp);
        Put(Turned(-h * Vec3::Unit(a), q_P), qm);
        const double fd = (joint->Potential(qp, c, load) - joint->Potential(qm, c, load)) / (2 * h);
        EXPECT_NEAR(g_w[a], fd, 1e-8) << law << " omega_P " << a;
      }
      // PullBack is the transpose of the tangent map (omega_P, dphi) -> (dr_C, omega_C):
      // f . dr_C + mu . omega_C = g_omega_P . omega_P + g_c . dphi for every direction.
      const double r_P[3] = {0.1, 0.2, 0.3};
      const Vec3 f(u(gen), u(gen), u(gen)), mu(u(gen), u(gen), u(gen));
      double g_wp[3], g_cp[2];
      joint->PullBack(qP, c, f.data(), mu.data(), g_wp, g_cp);
      std::normal_distribution<double> n;
      for (int d = 0; d < 3; ++d) {
        const Vec3 omega(n(gen), n(gen), n(gen));
        const double dphi[2] = {n(gen), n(gen)};
        double rp[3], qCp[4], rm[3], qCm[4], qa[4], qb[4];
        const double cp[2] = {c[0] + h * dphi[0], c[1] + h * dphi[1]};
        const double cm[2] = {c[0] - h * dphi[0], c[1] - h * dphi[1]};
        Put(Turned(h * omega, q_P), qa);
        Put(Turned(-h * omega, q_P), qb);
        joint->ChildFrame(r_P, qa, cp, rp, qCp);
        joint->ChildFrame(r_P, qb, cm, rm, qCm);
        const Quat Qp(qCp[0], qCp[1], qCp[2], qCp[3]), Qm(qCm[0], qCm[1], qCm[2], qCm[3]);
        const Eigen::AngleAxisd rel(Qp * Qm.conjugate());
        const Vec3 omega_C = rel.angle() * rel.axis() / (2 * h);
        const Vec3 dr_C = (Vec3(rp[0], rp[1], rp[2]) - Vec3(rm[0], rm[1], rm[2])) / (2 * h);
        const double lhs = f.dot(dr_C) + mu.dot(omega_C);
        const double rhs =
            Vec3(g_wp[0], g_wp[1], g_wp[2]).dot(omega) + g_cp[0] * dphi[0] + g_cp[1] * dphi[1];
        EXPECT_NEAR(lhs, rhs, 1e-7 * (1 + std::abs(rhs))) << law;
      }
    }
  }
}

TEST(UniversalJoint, SquaresEqualThePotentialWhereSupported) {
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(-2, 2);
  TransmittedLoad moment;
  moment.M_W = Vec3(0.4, 1.1, -0.6);
  const TransmittedLoad none;
  struct Case {
    const char *law1, *law2;
    double K2;
    const TransmittedLoad* load;
    bool supported;
  } cases[] = {{"linear", "linear", 0.8, &moment, true},
               {"cosine", "cosine", 0.8, &none, true},
               {"cosine", "linear", 0.0, &none, true},
               {"cosine", "linear", 0.8, &moment, false},
               {"linear", "linear", 0.0, &moment, false}};
  for (const Case& k : cases) {
    const auto joint = MakeJointModel(Universal(1, 3, 2.0, k.K2, k.law1, k.law2),
                                      RandomRotation(gen), Mat3::Identity());
    std::string why;
    EXPECT_EQ(joint->SquaresSupported(*k.load, &why), k.supported) << k.law1 << " " << k.law2;
    if (!k.supported) {
      EXPECT_NE(why.find("universal joint"), std::string::npos) << why;
      continue;
    }
    ASSERT_EQ(joint->NumSquares(), 8);
    for (int trial = 0; trial < 4; ++trial) {
      double qP[4], c[2] = {u(gen), u(gen)}, res[8];
      Put(RandomRotation(gen), qP);
      joint->Squares(qP, c, *k.load, res);
      double half = 0;
      for (double r : res) half += 0.5 * r * r;
      EXPECT_NEAR(half + joint->SquaresConstant(*k.load), joint->Potential(qP, c, *k.load), 1e-13)
          << k.law1 << " " << k.law2;
    }
  }
}

// Two beams on a universal joint, R_1 not keeping any director, a tip force and an end moment.
Scene TwoLinksOnACross(int elements, const std::string& law) {
  Scene s = Chain(2, elements, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.beams[1].rotation = Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  s.joints[0] = Universal(1, 2, 2.0, 0.7, law, "linear");
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(0.3, -1.0, 0.2)),
             Load(LoadType::kTipMoment, 1, Vec3(0.1, 0.2, -0.3))};
  return s;
}

// In the assembled problem the analytic tangent gradient (PullBack, PotentialGradient) equals
// automatic differentiation of the potential, and its Hessian central differences.
TEST(UniversalJoint, AssembledTangentIsExact) {
  for (const char* law : {"cosine", "linear"}) {
    const Problem p(TwoLinksOnACross(3, law));
    const EnergyModel energy(p);
    const TangentModel tangent(p);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const VecX x = RandomConfiguration(p, 0.6, seed);
      VecX g_ad, g, gp, gm;
      const double e_ad = energy.Gradient(x, &g_ad);
      EXPECT_NEAR(tangent.Gradient(x, &g), e_ad, 1e-11 * (1 + std::abs(e_ad)));
      EXPECT_LE((g - g_ad).norm(), 1e-10 * (1 + g_ad.norm())) << law;
      SparseMatrix H;
      tangent.Assemble(x, &g, &H);
      Eigen::MatrixXd L = Eigen::MatrixXd(H), Hd = L + L.transpose();
      Hd.diagonal() = L.diagonal();
      const int n = p.tangent_size();
      Eigen::MatrixXd Hfd(n, n);
      VecX xi = VecX::Zero(n), xp, xm;
      for (int j = 0; j < n; ++j) {
        xi[j] = 1e-6;
        Retract(p, x, xi, &xp);
        xi[j] = -1e-6;
        Retract(p, x, xi, &xm);
        xi[j] = 0;
        tangent.Gradient(xp, &gp);
        tangent.Gradient(xm, &gm);
        Hfd.col(j) = (gp - gm) / 2e-6;
      }
      const Eigen::MatrixXd Hsym = 0.5 * (Hfd + Hfd.transpose());  // no aliasing
      EXPECT_LE((Hd - Hsym).norm(), 1e-6 * Hsym.norm()) << law << " seed " << seed;
    }
  }
}

// ---------------------------------------------------------------- two springs, rigid links

// Links along x (d1 = z, d2 = -y, d3 = x), clamped; a universal joint about d1 then the turned
// d2, springs K1 != K2; a tip force F on the child of length l2. For rigid links the child's
// direction is d = R_P Rot(e_1, phi1) Rot(e_2, phi2) e_3 and the moment about the joint
// m = l2 d x F, so the equilibrium is Q1'(phi1) = a1 . m, Q2'(phi2) = a2 . m (the derivatives
// of F . l2 d along the two turns), a 2 x 2 nonlinear system solved here by Newton.
constexpr double kK1 = 0.8, kK2 = 1.5, kL2 = 1.0;
const Vec3 kForce(0.2, -0.6, 0.5);

Vec3 RigidResidual(const Vec3& phi, PivotLaw law1, PivotLaw law2) {
  const Mat3 R_P = FrameFromDirectionNormal(Vec3::UnitX(), Vec3::UnitZ());
  const Mat3 R1 = R_P * Rot(0, phi[0]);
  const Vec3 a1 = R_P.col(0), a2 = R1.col(1), d = (R1 * Rot(1, phi[1])).col(2);
  const Vec3 m = kL2 * d.cross(kForce);
  const auto dQ = [](PivotLaw l, double K, double p) {
    return l == PivotLaw::kCosine ? K * std::sin(p) : K * p;
  };
  return Vec3(dQ(law1, kK1, phi[0]) - a1.dot(m), dQ(law2, kK2, phi[1]) - a2.dot(m), 0);
}

Vec3 RigidAngles(PivotLaw law1, PivotLaw law2) {
  Vec3 phi = Vec3::Zero();
  for (int it = 0; it < 50; ++it) {
    const Vec3 r = RigidResidual(phi, law1, law2);
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = 1e-7;
      const Vec3 d =
          (RigidResidual(phi + e, law1, law2) - RigidResidual(phi - e, law1, law2)) / 2e-7;
      J.col(k) = d.head<2>();
    }
    const Eigen::Vector2d step = J.lu().solve(r.head<2>());
    phi.head<2>() -= step;
    if (step.norm() < 1e-15) break;
  }
  return phi;
}

Scene StiffTwoSprings(int elements, PivotLaw law1, PivotLaw law2) {
  const double stiff = 1e8;
  Scene s = Chain(2, elements, IsoSection(stiff, stiff, stiff, stiff));
  s.beams[1].length = kL2;
  s.joints[0] = Universal(1, 2, kK1, kK2, PivotLawName(law1), PivotLawName(law2));
  s.loads = {Load(LoadType::kTipForce, 1, kForce)};
  return s;
}

TEST(UniversalJoint, StiffLinksOnTwoSpringsMatchTheRigidEquilibrium) {
  const struct {
    PivotLaw law1, law2;
  } laws[] = {{PivotLaw::kLinear, PivotLaw::kLinear}, {PivotLaw::kCosine, PivotLaw::kLinear}};
  for (const auto& l : laws) {
    const Vec3 exact = RigidAngles(l.law1, l.law2);
    ASSERT_LT(RigidResidual(exact, l.law1, l.law2).norm(), 1e-14);
    // Both angles far from zero: a second axis not turned by the first would be off by ~0.1.
    EXPECT_GT(std::abs(exact[0]), 0.3);
    EXPECT_GT(std::abs(exact[1]), 0.2);
    for (const std::string& solver : SolverNames()) {
      for (int n : {4, 16}) {
        const Problem p(StiffTwoSprings(n, l.law1, l.law2));
        VecX x = p.x_ref();
        SolverOptions o;
        o.tolerance = 1e-10;
        const Report r = MakeSolver(solver)->Solve(p, o, &x);
        ASSERT_TRUE(r.converged()) << solver << " N = " << n << ": " << r.FullReport();
        const double e = std::max(std::abs(JointCoordinate(p, x, 0, 0) - exact[0]),
                                  std::abs(JointCoordinate(p, x, 0, 1) - exact[1]));
        std::printf("[universal %s/%s %s N=%d] phi %.10f %.10f exact %.10f %.10f, |dphi| %.2e\n",
                    PivotLawName(l.law1), PivotLawName(l.law2), solver.c_str(), n,
                    JointCoordinate(p, x, 0, 0), JointCoordinate(p, x, 0, 1), exact[0], exact[1],
                    e);
        EXPECT_LT(e, 1e-6) << solver << " N = " << n;
        EXPECT_EQ(r.negative_eigenvalues, 0) << solver;
      }
    }
  }
}

// The reference of the case universal-two-springs (bench/cases/universal_two_springs_case.cc):
// the shooting of the chain with the joint as a pivot about d1, a link of length `gap` and a
// pivot about that link's d2. For stiff links it is the rigid-link root above, and the gap
// does not matter.
TEST(UniversalJoint, TwoPivotsInSeriesAreTheUniversalJoint) {
  const double stiff = 1e9;
  const Section sec = IsoSection(stiff, stiff, stiff, stiff);
  const auto shoot = [&](double gap) {
    Scene s = Chain(2, 4, sec);
    s.beams.insert(s.beams.begin() + 1, s.beams[1]);
    s.beams[1].id = "gap";
    s.beams[1].length = gap;
    s.joints = {JointSpec::Pivot(0, kK1, PivotLaw::kLinear),
                JointSpec::Pivot(1, kK2, PivotLaw::kLinear)};
    s.loads = {Load(LoadType::kTipForce, 2, kForce)};
    const ShootingResult r = SolveByShooting(s, ShootingOptions{});
    EXPECT_TRUE(r.converged) << r.BriefReport();
    return Vec3(r.joint_angles[0], r.joint_angles[1], 0);
  };
  const Vec3 rigid = RigidAngles(PivotLaw::kLinear, PivotLaw::kLinear);
  const Vec3 tight = shoot(1e-12), loose = shoot(1e-9);
  std::printf("[two pivots] rigid %.12f %.12f, gap 1e-12: %.12f %.12f, gap 1e-9: %.12f %.12f\n",
              rigid[0], rigid[1], tight[0], tight[1], loose[0], loose[1]);
  EXPECT_LT((tight - rigid).norm(), 1e-7);
  EXPECT_LT((tight - loose).norm(), 1e-8);
}

// The shooting reference across the universal joint itself (its model's ChildFrame, PullBack and
// spring gradient, no code of its type in the shooting): for stiff links the rigid-link root
// above, for both laws; for elastic links (EI = 10, where no closed form exists) the shooting of
// the two pivots in series 1e-12 apart, angles and tip.
TEST(UniversalJoint, ShootingCrossesTheJointItself) {
  const auto two_pivots = [](const Scene& scene) {
    Scene s = scene;
    s.beams.insert(s.beams.begin() + 1, s.beams[1]);
    s.beams[1].id = "gap";
    s.beams[1].length = 1e-12;
    s.joints = {JointSpec::Pivot(0, kK1, PivotLaw::kLinear),
                JointSpec::Pivot(1, kK2, PivotLaw::kLinear)};
    s.loads = {Load(LoadType::kTipForce, 2, kForce)};
    return s;
  };
  const double stiff = 1e9;
  for (const PivotLaw law1 : {PivotLaw::kLinear, PivotLaw::kCosine}) {
    Scene s = StiffTwoSprings(4, law1, PivotLaw::kLinear);
    for (BeamSpec& b : s.beams) b.section = IsoSection(stiff, stiff, stiff, stiff);
    const ShootingResult r = SolveByShooting(s, ShootingOptions{});
    ASSERT_TRUE(r.converged) << r.BriefReport();
    ASSERT_EQ(r.joint_states.size(), 1u);
    ASSERT_EQ(r.joint_states[0].size(), 2u);
    EXPECT_EQ(r.joint_states[0][0].name, "angle1");
    EXPECT_EQ(r.joint_states[0][1].name, "angle2");
    EXPECT_EQ(r.joint_angles[0], 0.0);  // no single `angle`
    const Vec3 phi(r.joint_states[0][0].value, r.joint_states[0][1].value, 0);
    const Vec3 rigid = RigidAngles(law1, PivotLaw::kLinear);
    std::printf("[universal shooting %s] phi %.12f %.12f, rigid %.12f %.12f, %d iterations\n",
                PivotLawName(law1), phi[0], phi[1], rigid[0], rigid[1], r.iterations);
    EXPECT_LT((phi - rigid).norm(), 1e-7);
  }
  // Elastic links: the case universal-two-springs' scene.
  Scene s = Chain(2, 4, IsoSection(1e3, 1e3, 10, 10));
  s.beams[1].length = kL2;
  s.joints[0] = Universal(1, 2, kK1, kK2, "linear", "linear");
  s.loads = {Load(LoadType::kTipForce, 1, kForce)};
  const ShootingResult direct = SolveByShooting(s, ShootingOptions{});
  const ShootingResult series = SolveByShooting(two_pivots(s), ShootingOptions{});
  ASSERT_TRUE(direct.converged) << direct.BriefReport();
  ASSERT_TRUE(series.converged) << series.BriefReport();
  const double e1 = std::abs(direct.joint_coordinates[0][0] - series.joint_angles[0]);
  const double e2 = std::abs(direct.joint_coordinates[0][1] - series.joint_angles[1]);
  const double e_tip = (direct.beams[1].tip_position_W - series.beams[2].tip_position_W).norm();
  std::printf("[universal elastic] direct %.12f %.12f, two pivots %.12f %.12f, |dtip| %.2e\n",
              direct.joint_coordinates[0][0], direct.joint_coordinates[0][1],
              series.joint_angles[0], series.joint_angles[1], e_tip);
  EXPECT_GT(std::abs(direct.joint_coordinates[0][0] -
                     RigidAngles(PivotLaw::kLinear, PivotLaw::kLinear)[0]),
            1e-3);  // elastic links: not the rigid root
  EXPECT_LT(e1, 1e-9);
  EXPECT_LT(e2, 1e-9);
  EXPECT_LT(e_tip, 1e-9);
  EXPECT_LT((direct.base_moment_W - series.base_moment_W).norm(), 1e-9);
}

// ---------------------------------------------------------------- scene keys and outputs

std::string TwoBeams(const std::string& joint, const std::string& rotation = "identity") {
  return "name: t\nbeams:\n"
         "  - {id: b1, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "  - {id: b2, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1},\n"
         "     rotation: " +
         rotation +
         "}\n"
         "joints:\n  - " +
         joint + "\n";
}

void ExpectError(const std::string& joint, const std::string& key, const std::string& fragment) {
  try {
    ReadSceneString(TwoBeams(joint), "u.yaml");
    ADD_FAILURE() << "no InputError for " << joint;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), 7) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(UniversalJoint, SceneKeys) {
  // R_1 is unrestricted: a turn about an oblique axis keeps no director.
  const Scene s = ReadSceneString(
      TwoBeams("{type: universal, axes: [3, 1], kappa: [2, 0.5], law: [linear, cosine]}",
               "{axis: [1, 1, 1], angle: 0.8}"),
      "u.yaml");
  EXPECT_EQ(s.joints[0].type, "universal");
  EXPECT_EQ(s.joints[0].values,
            Universal(3, 1, 2, 0.5, "linear", "cosine").values);  // the file's = the code's
  EXPECT_EQ(s.joints[0].Directors("axes"), (std::array<int, 2>{2, 0}));
  ExpectError("{type: universal, axes: [2, 2], kappa: [1, 1]}", "joints[0].axes",
              "got [2, 2], expected a pair [i, j] of different director indices");
  ExpectError("{type: universal, axes: [1, 4], kappa: [1, 1]}", "joints[0].axes[1]", "got 4");
  ExpectError("{type: universal, axes: 1, kappa: [1, 1]}", "joints[0].axes", "expected a pair");
  ExpectError("{type: universal, axes: [1, 2], kappa: [1]}", "joints[0].kappa",
              "a sequence of 1 items, expected a pair [K1, K2]");
  ExpectError("{type: universal, axes: [1, 2], kappa: [1, -2]}", "joints[0].kappa[1]",
              "got -2, expected a pair [K1, K2] of spring stiffnesses >= 0");
  ExpectError("{type: universal, axes: [1, 2], kappa: [1, 1], law: [linear]}", "joints[0].law",
              "expected one of cosine, linear, or a list of 2 of them");
  ExpectError("{type: universal, axes: [1, 2], kappa: [1, 1], law: cubic}", "joints[0].law",
              "got 'cubic', expected one of cosine, linear");
  ExpectError("{type: universal, axes: [1, 2]}", "joints[0].kappa", "missing");
  ExpectError("{type: universal, axis: 1, axes: [1, 2], kappa: [1, 1]}", "joints[0].axis",
              "is not a key of a universal joint, allowed keys: type, axes, kappa, law");
  ExpectError("{type: universal, axees: [1, 2], kappa: [1, 1]}", "joints[0].axees",
              "did you mean 'axes'?");
}

TEST(UniversalJoint, StateAndDrawingHints) {
  const Problem p(TwoLinksOnACross(3, "linear"));
  const VecX x = RandomConfiguration(p, 0.4, 2);
  const JointState st = JointStateAt(p, x, 0);
  EXPECT_EQ(st.type, "universal");
  EXPECT_EQ(st.draw_kind, "cross");
  ASSERT_EQ(st.values.size(), 2u);
  EXPECT_EQ(st.values[0].first, "angle1");
  EXPECT_EQ(st.values[1].first, "angle2");
  EXPECT_EQ(st.values[1].second, JointCoordinate(p, x, 0, 1));
  EXPECT_EQ(st.angle, 0.0);  // no single `angle`: the contract's "0 without one"
  EXPECT_FALSE(st.at_bound);
  const Mat3 R_P = NodeFrames(p, x)[0].back().q.toRotationMatrix();
  ASSERT_EQ(st.draw_axes.size(), 2u);
  EXPECT_LT((st.draw_axes[0] - R_P.col(0)).norm(), 1e-14);
  EXPECT_LT((st.draw_axes[1] - R_P * Rot(0, st.values[0].second).col(1)).norm(), 1e-14);
}

}  // namespace
}  // namespace jb
