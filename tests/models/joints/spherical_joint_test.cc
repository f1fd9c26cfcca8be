// SPDX-License-Identifier: MIT
// The spherical (ball) joint (models/joints/spherical_joint.cc) and the rotation coordinate
// block it declares:
//   * kinematics: the child frame equals R_P exp(hat(theta)) R_PC computed with Eigen's
//     AngleAxis, positions continuous; theta = log q_J accumulated past pi;
//   * the law 1/2 sum K_i theta_i^2 (isotropic and per director) and the work of a moment;
//   * PotentialGradient and PullBack against central differences along q_J <- exp(omega) q_J,
//     also near theta = 0 and beyond pi, and the sum-of-squares form;
//   * the assembled problem: the analytic tangent gradient equals automatic differentiation of
//     the potential, its Hessian central differences of the gradient;
//   * stiff links on a ball under an oblique tip force: the solved rotation is the root of the
//     3 x 3 rigid-link equilibrium R_P^T (l2 d x F) = J_l^{-T}(theta) K theta with every solver;
//   * the scene keys (one number or three), their messages, the outputs' state and drawing.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "bench/cases/reference/shooting.h"
#include "bench/harness/joint_state.h"
#include "models/energy_model.h"
#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/rotation.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "models/tangent_model.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

JointSpec Spherical(const std::vector<double>& K) {  // one number: isotropic
  return MakeJointSpec("spherical", {{"kappa", K.size() == 1 ? JointValue(K[0]) : JointValue(K)}});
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

Mat3 ExpMat(const Vec3& theta) {
  const double t = theta.norm();
  return t == 0 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(t, theta / t));
}

// q_J = exp(theta) as the block stores it (w x y z), from the closed form cos, sin.
void QuatOf(const Vec3& theta, double* q) {
  const double t = theta.norm();
  q[0] = std::cos(t / 2);
  for (int i = 0; i < 3; ++i) q[1 + i] = t == 0 ? 0.0 : std::sin(t / 2) * theta[i] / t;
}

// exp(omega) q, the block's retraction.
void TurnLeft(const Vec3& omega, const double* q, double* out) {
  double e[4];
  QuatExp(omega.data(), e);
  QuatMul(e, q, out);
}

TEST(SphericalJoint, ChildFrameIsTheClosedFormAndThetaIsAccumulated) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Quat q_P_ref = RandomRotation(gen);
  const Mat3 R_PC = RandomRotation(gen).toRotationMatrix();
  const auto joint = MakeJointModel(Spherical({2.0}), q_P_ref, R_PC);
  ASSERT_EQ(joint->NumCoordinates(), 1);
  EXPECT_EQ(joint->Kind(0), CoordinateKind::kRotation);
  EXPECT_EQ(joint->AmbientSize(), 4);
  EXPECT_EQ(joint->TangentSize(), 3);
  for (double angle : {0.0, 1e-9, 0.3, 2.0, 3.0, 3.5, 5.5}) {  // past pi: accumulated
    const Vec3 axis = Vec3(u(gen), u(gen), u(gen)).normalized();
    const Vec3 theta = angle * axis;
    const Quat q_P = RandomRotation(gen);
    double qP[4], qJ[4], r_C[3], q_C[4];
    const double r_P[3] = {u(gen), u(gen), u(gen)};
    Put(q_P, qP);
    QuatOf(theta, qJ);
    joint->ChildFrame(r_P, qP, qJ, r_C, q_C);
    const Mat3 expected = q_P.toRotationMatrix() * ExpMat(theta) * R_PC;
    EXPECT_LT((Quat(q_C[0], q_C[1], q_C[2], q_C[3]).toRotationMatrix() - expected).norm(), 1e-14);
    EXPECT_EQ(Vec3(r_C[0], r_C[1], r_C[2]), Vec3(r_P[0], r_P[1], r_P[2]));
    const auto state = joint->State(qJ);
    ASSERT_EQ(state.size(), 3u);
    EXPECT_EQ(state[0].name, "rotation_1");
    EXPECT_EQ(state[2].name, "rotation_3");
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(state[i].value, theta[i], 1e-13) << angle;
  }
}

TEST(SphericalJoint, TheLawIsHalfKThetaSquaredMinusTheWorkOfTheMoment) {
  std::mt19937 gen(12);
  const Vec3 K(1.5, 0.4, 2.5), theta(0.7, -1.1, 0.4);
  double qJ[4], qP[4];
  QuatOf(theta, qJ);
  const Quat q_P = RandomRotation(gen);
  Put(q_P, qP);
  TransmittedLoad load;
  load.M_W = Vec3(0.3, -0.8, 0.5);
  const auto aniso =
      MakeJointModel(Spherical({K[0], K[1], K[2]}), Quat::Identity(), Mat3::Identity());
  const double expected =
      0.5 * theta.dot(K.asDiagonal() * theta) - load.M_W.dot(q_P.toRotationMatrix() * theta);
  EXPECT_NEAR(aniso->Potential(qP, qJ, load), expected, 1e-14);
  // One number is isotropic: K |theta|^2 / 2.
  const auto iso = MakeJointModel(MakeJointSpec("spherical", {{"kappa", 3.0}}), Quat::Identity(),
                                  Mat3::Identity());
  EXPECT_NEAR(iso->Potential(qP, qJ, TransmittedLoad{}), 1.5 * theta.squaredNorm(), 1e-14);
}

// Gradients with respect to omega_P (q_P <- exp(omega_P) q_P) and omega (q_J <- exp(omega) q_J)
// against central differences, and PullBack against the child frame's tangent map.
TEST(SphericalJoint, GradientsAndPullBackMatchCentralDifferences) {
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(-1, 1);
  TransmittedLoad load;
  load.n_W = Vec3(0.3, -0.2, 0.5);
  load.M_W = Vec3(0.7, -0.4, 0.9);
  const double h = 1e-6;
  for (const std::vector<double>& K :
       std::vector<std::vector<double>>{{2.0}, {1.5, 0.4, 2.5}, {0.0, 1.0, 3.0}}) {
    const auto joint = MakeJointModel(Spherical(K), RandomRotation(gen), Mat3::Identity());
    for (double angle : {0.0, 1e-3, 0.8, 2.9, 4.0}) {
      const Vec3 theta = angle * Vec3(u(gen), u(gen), u(gen)).normalized();
      double qJ[4], qP[4], g_w[3], g_c[3];
      QuatOf(theta, qJ);
      Put(RandomRotation(gen), qP);
      const double e = joint->PotentialGradient(qP, qJ, load, g_w, g_c);
      EXPECT_NEAR(e, joint->Potential(qP, qJ, load), 1e-14);
      for (int i = 0; i < 3; ++i) {
        const Vec3 d = h * Vec3::Unit(i);
        double p[4], m[4];
        TurnLeft(d, qJ, p);
        TurnLeft(-d, qJ, m);
        const double fd_c =
            (joint->Potential(qP, p, load) - joint->Potential(qP, m, load)) / (2 * h);
        EXPECT_NEAR(g_c[i], fd_c, 1e-8 * (1 + std::abs(fd_c))) << "angle " << angle << " i " << i;
        TurnLeft(d, qP, p);
        TurnLeft(-d, qP, m);
        const double fd_w =
            (joint->Potential(p, qJ, load) - joint->Potential(m, qJ, load)) / (2 * h);
        EXPECT_NEAR(g_w[i], fd_w, 1e-8 * (1 + std::abs(fd_w))) << "angle " << angle << " i " << i;
      }
      // PullBack: the gradient of f(R_C) = mu . (rotation vector of R_C R_C0^T) + f . r_C.
      const Vec3 mu(u(gen), u(gen), u(gen)), f(u(gen), u(gen), u(gen));
      double gw[3], gc[3];
      joint->PullBack(qP, qJ, f.data(), mu.data(), gw, gc);
      const double r0[3] = {0, 0, 0};
      double rC[3], qC0[4];
      joint->ChildFrame(r0, qP, qJ, rC, qC0);
      const Quat QC0(qC0[0], qC0[1], qC0[2], qC0[3]);
      for (int i = 0; i < 3; ++i) {
        const Vec3 d = h * Vec3::Unit(i);
        double p[4], m[4], qCp[4], qCm[4];
        TurnLeft(d, qJ, p);
        TurnLeft(-d, qJ, m);
        joint->ChildFrame(r0, qP, p, rC, qCp);
        joint->ChildFrame(r0, qP, m, rC, qCm);
        const Eigen::AngleAxisd ap(Quat(qCp[0], qCp[1], qCp[2], qCp[3]) * QC0.conjugate());
        const Eigen::AngleAxisd am(Quat(qCm[0], qCm[1], qCm[2], qCm[3]) * QC0.conjugate());
        const double fd = mu.dot(ap.angle() * ap.axis() - am.angle() * am.axis()) / (2 * h);
        EXPECT_NEAR(gc[i], fd, 1e-8);
      }
      for (int i = 0; i < 3; ++i) EXPECT_EQ(gw[i], mu[i]);
    }
  }
}

TEST(SphericalJoint, SquaresEqualThePotentialWhereSupported) {
  std::mt19937 gen(14);
  std::uniform_real_distribution<double> u(-2, 2);
  TransmittedLoad moment;
  moment.M_W = Vec3(0.4, 1.1, -0.6);
  const TransmittedLoad none;
  struct Case {
    std::vector<double> K;
    const TransmittedLoad* load;
    bool supported;
  } cases[] = {{{2.0}, &moment, true},
               {{1.5, 0.4, 2.5}, &moment, true},
               {{0.0, 1.0, 2.0}, &none, true},
               {{0.0, 1.0, 2.0}, &moment, false},
               {{0.0}, &none, true}};
  for (const Case& k : cases) {
    const auto joint = MakeJointModel(Spherical(k.K), RandomRotation(gen), Mat3::Identity());
    std::string why;
    EXPECT_EQ(joint->SquaresSupported(*k.load, &why), k.supported);
    if (!k.supported) {
      EXPECT_NE(why.find("spherical joint"), std::string::npos) << why;
      continue;
    }
    ASSERT_EQ(joint->NumSquares(), 6);
    for (int trial = 0; trial < 4; ++trial) {
      double qP[4], qJ[4], res[6];
      Put(RandomRotation(gen), qP);
      QuatOf(Vec3(u(gen), u(gen), u(gen)), qJ);
      joint->Squares(qP, qJ, *k.load, res);
      double half = 0;
      for (double r : res) half += 0.5 * r * r;
      EXPECT_NEAR(half + joint->SquaresConstant(*k.load), joint->Potential(qP, qJ, *k.load), 1e-13);
    }
  }
}

// Two beams on a ball, R_1 a general rotation, a tip force and an end moment.
Scene TwoLinksOnABall(int elements, const std::vector<double>& K) {
  Scene s = Chain(2, elements, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.beams[1].rotation = Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  s.joints[0] = Spherical(K);
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(0.3, -1.0, 0.2)),
             Load(LoadType::kTipMoment, 1, Vec3(0.1, 0.2, -0.3))};
  return s;
}

TEST(SphericalJoint, AssembledTangentIsExact) {
  for (const std::vector<double>& K : std::vector<std::vector<double>>{{2.0}, {1.5, 0.4, 2.5}}) {
    const Problem p(TwoLinksOnABall(3, K));
    const EnergyModel energy(p);
    const TangentModel tangent(p);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const VecX x = RandomConfiguration(p, 0.6, seed);
      VecX g_ad, g, gp, gm;
      const double e_ad = energy.Gradient(x, &g_ad);
      EXPECT_NEAR(tangent.Gradient(x, &g), e_ad, 1e-11 * (1 + std::abs(e_ad)));
      EXPECT_LE((g - g_ad).norm(), 1e-10 * (1 + g_ad.norm()));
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
      const Eigen::MatrixXd Hsym = 0.5 * (Hfd + Hfd.transpose());
      EXPECT_LE((Hd - Hsym).norm(), 1e-6 * Hsym.norm()) << "seed " << seed;
    }
  }
}

// ---------------------------------------------------------------- stiff links on a ball

// Links along x, clamped; a ball with springs K on the parent's end directors; a tip force F on
// the child of length l2. For rigid links the child's axis is d = R_P exp(hat(theta)) e3 (its
// frame R_P exp(hat(theta)) with R_1 = I), the moment about the joint m = l2 d x F, and the
// equilibrium is the stationarity of 1/2 theta^T K theta - F . l2 d over theta, solved here by
// Newton on the gradient in theta (central differences of the energy: independent of the
// joint's J_l^{-T} algebra).
constexpr double kL2 = 1.0;
const Vec3 kForce(0.3, -1.0, 0.5);

double RigidEnergy(const Vec3& theta, const Vec3& K) {
  const Mat3 R_P = FrameFromDirectionNormal(Vec3::UnitX(), Vec3::UnitZ());
  const Vec3 d = (R_P * ExpMat(theta)).col(2);
  return 0.5 * theta.dot(K.asDiagonal() * theta) - kL2 * kForce.dot(d);
}

Vec3 RigidGradient(const Vec3& theta, const Vec3& K) {
  Vec3 g;
  const double h = 1e-5;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = h * Vec3::Unit(i);
    g[i] = (RigidEnergy(theta + e, K) - RigidEnergy(theta - e, K)) / (2 * h);
  }
  return g;
}

Vec3 RigidRotation(const Vec3& K) {
  Vec3 theta = Vec3::Zero();
  for (int it = 0; it < 60; ++it) {
    Mat3 J;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = 1e-4 * Vec3::Unit(k);
      J.col(k) = (RigidGradient(theta + e, K) - RigidGradient(theta - e, K)) / 2e-4;
    }
    const Vec3 step = J.lu().solve(RigidGradient(theta, K));
    theta -= step;
    if (step.norm() < 1e-14) break;
  }
  return theta;
}

TEST(SphericalJoint, StiffLinksOnABallMatchTheRigidEquilibrium) {
  for (const Vec3& K : {Vec3(1.2, 1.2, 1.2), Vec3(0.8, 1.5, 2.2)}) {
    const Vec3 exact = RigidRotation(K);
    ASSERT_LT(RigidGradient(exact, K).norm(), 1e-9);
    // The link turns out of every symmetry plane: both bending components of theta (about
    // d1, d2 of the parent's end) are large; the twist theta_3 is small (isotropic: none).
    EXPECT_GT(std::min(std::abs(exact[0]), std::abs(exact[1])), 0.2);
    for (const std::string& solver : SolverNames()) {
      for (int n : {4, 16}) {
        const double stiff = 1e8;
        Scene s = Chain(2, n, IsoSection(stiff, stiff, stiff, stiff));
        s.beams[1].length = kL2;
        s.joints[0] = Spherical({K[0], K[1], K[2]});
        s.loads = {Load(LoadType::kTipForce, 1, kForce)};
        const Problem p(s);
        VecX x = p.x_ref();
        SolverOptions o;
        o.tolerance = 1e-10;
        const Report r = MakeSolver(solver)->Solve(p, o, &x);
        ASSERT_TRUE(r.converged()) << solver << " N = " << n << ": " << r.FullReport();
        const JointState st = JointStateAt(p, x, 0);
        ASSERT_EQ(st.values.size(), 3u);
        const Vec3 theta(st.values[0].second, st.values[1].second, st.values[2].second);
        std::printf("[ball K=(%g,%g,%g) %s N=%d] |theta - exact| %.2e\n", K[0], K[1], K[2],
                    solver.c_str(), n, (theta - exact).norm());
        EXPECT_LT((theta - exact).norm(), 1e-6) << solver << " N = " << n;
        EXPECT_EQ(r.negative_eigenvalues, 0) << solver;
      }
    }
  }
}

// A support is a joint to the ground: one stiff link on a ball support has the rigid root above
// (the parent frame is the link's reference frame, the same R_P), with every solver.
TEST(SphericalJoint, BallSupportIsAJointToTheGround) {
  const Vec3 K(0.8, 1.5, 2.2);
  const Vec3 exact = RigidRotation(K);
  for (const std::string& solver : SolverNames()) {
    const double stiff = 1e8;
    Scene s = Chain(1, 8, IsoSection(stiff, stiff, stiff, stiff));
    s.beams[0].length = kL2;
    s.support.type = SupportType::kJoint;
    s.support.joint = Spherical({K[0], K[1], K[2]});
    s.loads = {Load(LoadType::kTipForce, 0, kForce)};
    const Problem p(s);
    ASSERT_EQ(p.support().coord_blocks.size(), 1u);
    VecX x = p.x_ref();
    SolverOptions o;
    o.tolerance = 1e-10;
    const Report r = MakeSolver(solver)->Solve(p, o, &x);
    ASSERT_TRUE(r.converged()) << solver << ": " << r.FullReport();
    double coords[4];
    SupportCoordinates(p, x, coords);
    const auto st = p.support().joint->State(coords);
    const Vec3 theta(st[0].value, st[1].value, st[2].value);
    EXPECT_LT((theta - exact).norm(), 1e-6) << solver;
    // Node 0 stays at the origin and turns by exp(theta) from the reference frame.
    const NodeFrame f0 = NodeFrames(p, x)[0][0];
    EXPECT_EQ(f0.r_W, Vec3::Zero());
    EXPECT_LT((f0.q.toRotationMatrix() - s.beams[0].rotation * ExpMat(theta)).norm(), 1e-12);
  }
}

// The shooting reference crosses a joint support at s = 0 (its parent frame fixed): for a stiff
// link it gives the rigid root, and for a flexible one the discretised solution converges to it
// at order 2.
TEST(SphericalJoint, ShootingCrossesABallSupport) {
  const Vec3 K(0.8, 1.5, 2.2);
  auto scene = [&](double stiff, int n) {
    Scene s = Chain(1, n, IsoSection(stiff, stiff, stiff, stiff));
    s.beams[0].length = kL2;
    s.support.type = SupportType::kJoint;
    s.support.joint = Spherical({K[0], K[1], K[2]});
    s.loads = {Load(LoadType::kTipForce, 0, kForce)};
    return s;
  };
  const ShootingResult rigid = SolveByShooting(scene(1e8, 4), ShootingOptions{});
  ASSERT_TRUE(rigid.converged) << rigid.BriefReport();
  ASSERT_EQ(rigid.support_state.size(), 3u);
  const Vec3 theta_rigid(rigid.support_state[0].value, rigid.support_state[1].value,
                         rigid.support_state[2].value);
  EXPECT_LT((theta_rigid - RigidRotation(K)).norm(), 1e-6);
  const double EI = 2.0;
  const ShootingResult ref = SolveByShooting(scene(EI, 4), ShootingOptions{});
  ASSERT_TRUE(ref.converged) << ref.BriefReport();
  const Vec3 tip = ref.beams[0].tip_position_W;
  std::vector<double> errors;
  for (int n : {8, 16, 32}) {
    const Problem p(scene(EI, n));
    VecX x = p.x_ref();
    SolverOptions o;
    o.tolerance = 1e-12;
    ASSERT_TRUE(MakeSolver("newton-rtr")->Solve(p, o, &x).converged());
    errors.push_back((NodeFrames(p, x)[0].back().r_W - tip).norm());
  }
  const double order = std::log2(errors[1] / errors[2]);
  std::printf("[ball support] tip errors %.3e %.3e %.3e, order %.3f\n", errors[0], errors[1],
              errors[2], order);
  EXPECT_NEAR(order, 2.0, 0.1);
}

TEST(SphericalJoint, SupportKeys) {
  const std::string text =
      "name: t\nbeams:\n"
      "  - {id: a, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
      "support: {type: spherical, kappa: [1, 2, 3]}\n";
  const Scene s = ReadSceneString(text, "s.yaml");
  EXPECT_EQ(s.support.type, SupportType::kJoint);
  EXPECT_EQ(s.support.joint.type, "spherical");
  EXPECT_EQ(s.support.joint.Numbers("kappa"), (std::vector<double>{1, 2, 3}));
  const Scene u = ReadSceneString(
      "name: t\nbeams:\n"
      "  - {id: a, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
      "support: {type: universal, axes: [1, 2], kappa: [1, 2]}\n",
      "s.yaml");
  EXPECT_EQ(u.support.joint.type, "universal");
  try {
    ReadSceneString(
        "name: t\nbeams:\n"
        "  - {id: a, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
        "support: {type: spherical, kappa: 1, axis: [0, 0, 1]}\n",
        "s.yaml");
    ADD_FAILURE() << "no error for a pivot key on a ball support";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "support.axis") << e.what();
    EXPECT_EQ(e.line(), 4) << e.what();
  }
}

// ---------------------------------------------------------------- scene keys and outputs

std::string TwoBeams(const std::string& joint) {
  return "name: t\nbeams:\n"
         "  - {id: a, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "  - {id: b, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "joints:\n  - " +
         joint + "\n";
}

void ExpectError(const std::string& joint, const std::string& key, const std::string& fragment) {
  try {
    ReadSceneString(TwoBeams(joint), "s.yaml");
    ADD_FAILURE() << "no InputError for " << joint;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), 6) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SphericalJoint, SceneKeys) {
  const Scene one = ReadSceneString(TwoBeams("{type: spherical, kappa: 2.5}"), "s.yaml");
  EXPECT_EQ(one.joints[0].type, "spherical");
  EXPECT_EQ(one.joints[0].Numbers("kappa"), (std::vector<double>{2.5, 2.5, 2.5}));
  EXPECT_EQ(one.joints[0].values, Spherical({2.5}).values);  // the file's = the code's
  const Scene three = ReadSceneString(TwoBeams("{type: spherical, kappa: [1, 0, 3]}"), "s.yaml");
  EXPECT_EQ(three.joints[0].Numbers("kappa"), (std::vector<double>{1, 0, 3}));
  ExpectError("{type: spherical, kappa: -1}", "joints[0].kappa", "got -1, expected a spring");
  ExpectError("{type: spherical, kappa: [1, -2, 0]}", "joints[0].kappa[1]", "got -2");
  ExpectError("{type: spherical, kappa: [1, 2]}", "joints[0].kappa", "[K1, K2, K3]");
  ExpectError("{type: spherical}", "joints[0].kappa", "kappa");
  ExpectError("{type: spherical, kappa: 1, kapa: 1}", "joints[0].kapa", "kappa");
}

TEST(SphericalJoint, StateAndDrawingHints) {
  const Problem p(TwoLinksOnABall(3, {2.0}));
  const VecX x = RandomConfiguration(p, 0.4, 2);
  const JointState st = JointStateAt(p, x, 0);
  EXPECT_EQ(st.type, "spherical");
  EXPECT_EQ(st.draw_kind, "ball");
  EXPECT_TRUE(st.draw_axes.empty());
  // The state is the rotation of the child's start frame relative to the parent's end frame,
  // in the parent's end directors: R_P^T R_C(0) R_PC^T = exp(hat(theta)).
  const auto frames = NodeFrames(p, x);
  const Mat3 R_P = frames[0].back().q.toRotationMatrix();
  const Mat3 R_C = frames[1].front().q.toRotationMatrix();
  const Mat3 rel = R_P.transpose() * R_C * p.scene().beams[1].rotation.transpose();  // R_PC^T
  const Vec3 theta(st.values[0].second, st.values[1].second, st.values[2].second);
  EXPECT_LT((rel - ExpMat(theta)).norm(), 1e-12);
  EXPECT_GT(theta.norm(), 0.05);
}

}  // namespace
}  // namespace jb
