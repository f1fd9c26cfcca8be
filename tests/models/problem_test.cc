// SPDX-License-Identifier: MIT
// Invariants of the assembled problem, for every joint law, support, load and kinematics:
// energy and gradient vanish in the reference state; the sum-of-squares form equals the direct
// energy J + Q - L; gradients agree with central differences on the manifold; the constraints
// of K hold by construction.
#include "models/problem.h"

#include <gtest/gtest.h>

#include "models/energy_model.h"
#include "models/terms.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

using Case = NamedScene;

std::vector<Case> Cases() { return CoverageScenes(); }

// What these checks need of the built-in joints, written here from the report rather than
// taken from the models under test.
bool HasAngle(const JointSpec& js) { return js.type == "pivot" || js.type == "cylindrical"; }
bool HasSlide(const JointSpec& js) { return js.type == "prismatic" || js.type == "cylindrical"; }
Vec3 SlideAxis(const JointSpec& js) {
  return js.Vector(js.type == "cylindrical" ? "slide_axis" : "axis");
}
double SlideKappa(const JointSpec& js) {
  return js.Number(js.type == "cylindrical" ? "kappa_slide" : "kappa");
}

class ProblemTest : public ::testing::TestWithParam<Case> {};

TEST_P(ProblemTest, EnergyAndGradientVanishInTheReferenceState) {
  Problem p(GetParam().scene, {0, 0.0});  // loads scaled to zero
  EnergyModel e(p);
  VecX g;
  EXPECT_NEAR(e.Gradient(p.x_ref(), &g), 0.0, 1e-13);
  EXPECT_LT(g.lpNorm<Eigen::Infinity>(), 1e-11);
  Problem loaded(GetParam().scene);
  EXPECT_NEAR(EnergyModel(loaded).Energy(loaded.x_ref()), 0.0, 1e-13);
}

// In the reference state (stress free), the gradient is minus the applied nodal forces.
TEST_P(ProblemTest, GradientInTheReferenceStateIsTheLoad) {
  Scene s = GetParam().scene;
  std::erase_if(s.loads, [](const LoadSpec& l) { return l.type == LoadType::kTipMoment; });
  Problem p(s);
  VecX g;
  EnergyModel(p).Gradient(p.x_ref(), &g);
  VecX expected = VecX::Zero(p.tangent_size());
  for (const NodalForce& f : p.nodal_forces()) {
    // Node 0 is not an unknown: fixed on the first beam; on a later beam r_C = r_P (+ delta c),
    // so its force acts on the parent's last node.
    if (f.node == 0 && f.beam == 0) continue;
    const BeamLayout& bl = p.beams()[f.node == 0 ? f.beam - 1 : f.beam];
    const Block& b = p.blocks()[bl.PositionBlock(f.node == 0 ? bl.elements : f.node)];
    expected.segment<3>(b.tangent_offset) -= f.F_W;
  }
  // Joint coordinates see the forces at the child's node 0 and beyond; check nodes only.
  for (const Block& b : p.blocks())
    if (b.kind == BlockKind::kPosition || b.kind == BlockKind::kQuaternion)
      for (int k = 0; k < b.tangent_size; ++k)
        EXPECT_NEAR(g[b.tangent_offset + k], expected[b.tangent_offset + k], 1e-11);
}

// J + Q - L computed directly from node frames and coordinates, as in (17), (25), (26), (34).
// The two-angle and ball joints' own closed forms, independent of their models: the relative
// rotation R_P^T R_C R_PC^T (Rot(e_i, phi1) Rot(e_j, phi2) or exp(hat(theta))), the spring and
// the accumulated rotation vector (phi1 a1 + phi2 a2, R_P theta). `coords` are the joint's
// ambient values; theta from the quaternion with the angle 2 atan2(|v|, w), unwrapped.
Vec3 BallTheta(const double* q) {
  const Vec3 v(q[1], q[2], q[3]);
  const double s = v.norm();
  return s == 0 ? Vec3::Zero() : Vec3(2 * std::atan2(s, q[0]) / s * v);
}
struct TurnJoint {
  Mat3 relative = Mat3::Identity();
  double Q = 0;
  Vec3 theta_W = Vec3::Zero();
};
TurnJoint Turn(const JointSpec& js, const Mat3& R_P, const double* c) {
  TurnJoint t;
  if (js.type == "universal") {
    const auto ij = js.Directors("axes");
    const auto& K = js.Numbers("kappa");
    const auto& law = js.Words("law");
    const Mat3 R1 = Eigen::AngleAxisd(c[0], Vec3::Unit(ij[0])).toRotationMatrix();
    t.relative = R1 * Eigen::AngleAxisd(c[1], Vec3::Unit(ij[1])).toRotationMatrix();
    for (int k = 0; k < 2; ++k)
      t.Q += law[k] == "cosine" ? K[k] * (1 - std::cos(c[k])) : 0.5 * K[k] * c[k] * c[k];
    t.theta_W = c[0] * R_P.col(ij[0]) + c[1] * (R_P * R1).col(ij[1]);
  } else if (js.type == "spherical") {
    const Vec3 theta = BallTheta(c);
    const auto& K = js.Numbers("kappa");
    const double angle = theta.norm();
    if (angle > 0) t.relative = Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
    for (int i = 0; i < 3; ++i) t.Q += 0.5 * K[i] * theta[i] * theta[i];
    t.theta_W = R_P * theta;
  }
  return t;
}
bool IsTurn(const JointSpec& js) { return js.type == "universal" || js.type == "spherical"; }

double DirectEnergy(const Problem& p, const VecX& x) {
  const auto frames = NodeFrames(p, x);
  double J = 0, Q = 0, L = 0;
  std::vector<Vec3> theta(frames.size(), Vec3::Zero());  // accumulated rotation to beam tips
  Vec3 acc = Vec3::Zero();
  if (p.support().block >= 0) acc += x[p.blocks()[p.support().block].offset] * p.support().u0_W;
  if (p.support().joint) {
    double c[8];
    SupportCoordinates(p, x, c);
    const TurnJoint t = Turn(p.scene().support.joint, p.support().q_ref.toRotationMatrix(), c);
    Q += t.Q;
    acc += t.theta_W;
  }
  for (size_t b = 0; b < frames.size(); ++b) {
    const Section& sec = p.scene().beams[b].section;
    ElementData d;
    d.h = p.beams()[b].h;
    d.C = sec.C();
    d.D = sec.D();
    d.u0 = sec.curvature0;
    d.kinematics = p.scene().kinematics;
    if (b > 0) {
      const JointSpec& js = p.scene().joints[b - 1];
      const auto& cb = p.joint_layout(b - 1).coord_blocks;
      int k = 0;
      if (HasAngle(js)) {
        const double phi = x[p.blocks()[cb[k++]].offset];
        const double kappa = js.Number("kappa");
        Q += js.Word("law") == "cosine" ? kappa * (1 - std::cos(phi)) : 0.5 * kappa * phi * phi;
        acc += phi * (frames[b - 1].back().q * Vec3::Unit(js.Director("axis")));
      }
      if (IsTurn(js)) {
        double c[8];
        JointCoordinates(p, static_cast<int>(b) - 1, x, c);
        const TurnJoint t = Turn(js, frames[b - 1].back().q.toRotationMatrix(), c);
        Q += t.Q;
        acc += t.theta_W;
      }
      if (HasSlide(js)) {
        const Vec3 delta = frames[b - 1].back().r_W - frames[b].front().r_W;  // Delta of (34)
        Q += 0.5 * SlideKappa(js) * delta.squaredNorm();
      }
    }
    for (size_t n = 0; n + 1 < frames[b].size(); ++n) {
      const auto& f0 = frames[b][n];
      const auto& f1 = frames[b][n + 1];
      const double q0[4] = {f0.q.w(), f0.q.x(), f0.q.y(), f0.q.z()};
      const double q1[4] = {f1.q.w(), f1.q.x(), f1.q.y(), f1.q.z()};
      const auto s = ComputeStrains(d.kinematics, d.h, f0.r_W.data(), q0, f1.r_W.data(), q1);
      J += d.h * EnergyDensity(d, s);
      acc += Eigen::Map<const Vec3>(s.rot_W);
    }
    theta[b] = acc;
  }
  for (const NodalForce& f : p.nodal_forces()) L += f.F_W.dot(frames[f.beam][f.node].r_W);
  for (const EndMoment& m : p.end_moments()) L += m.M_W.dot(theta[m.beam]);
  return J + Q - L;
}

TEST_P(ProblemTest, SumOfSquaresEqualsDirectEnergy) {
  Problem p(GetParam().scene);
  // Every scene of the coverage set has one (a scene without would be a failure, not a skip).
  std::string why;
  ASSERT_TRUE(HasSquaresForm(p, &why)) << why;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    VecX x = RandomConfiguration(p, 0.2, seed);
    double sos = 0;
    for (const Term& t : p.terms()) {
      sos += SquaresConstant(p, t);
      auto cost = MakeSquaresCost(p, t);
      if (!cost) continue;
      std::vector<const double*> params;
      for (int b : t.blocks) params.push_back(x.data() + p.blocks()[b].offset);
      VecX r(cost->num_residuals());
      cost->Evaluate(params.data(), r.data(), nullptr);
      sos += 0.5 * r.squaredNorm();
    }
    const double direct = DirectEnergy(p, x);
    EXPECT_NEAR(sos, direct, 1e-12 * std::max(1.0, std::abs(direct))) << "seed " << seed;
    // The evaluator's energy is the same, measured from the reference state.
    EXPECT_NEAR(EnergyModel(p).Energy(x), direct - DirectEnergy(p, p.x_ref()),
                1e-12 * std::max(1.0, std::abs(direct)));
  }
}

TEST_P(ProblemTest, GradientMatchesCentralDifferencesOnTheManifold) {
  Problem p(GetParam().scene);
  EnergyModel e(p);
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const VecX x = RandomConfiguration(p, 0.2, seed);
    VecX g;
    e.Gradient(x, &g);
    for (int trial = 0; trial < 3; ++trial) {
      VecX xi(p.tangent_size());
      for (int i = 0; i < xi.size(); ++i) xi[i] = nd(gen);
      const double t = 1e-5;
      VecX xp, xm;
      Retract(p, x, t * xi, &xp);
      Retract(p, x, -t * xi, &xm);
      const double fd = (e.Energy(xp) - e.Energy(xm)) / (2 * t);
      const double an = g.dot(xi);
      EXPECT_NEAR(fd, an, 1e-6 * std::max(1.0, std::abs(an))) << "seed " << seed;
    }
  }
}

TEST_P(ProblemTest, ConstraintsOfKHoldAtRandomConfigurations) {
  Problem p(GetParam().scene);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const VecX x = RandomConfiguration(p, 0.5, seed);
    EXPECT_LT(QuaternionDrift(p, x), 1e-14);
    EXPECT_EQ(BoundViolation(p, x), 0.0);
    const auto fr = NodeFrames(p, x);
    // Supports (8), (9): r(0) = 0; clamp d_j(0) = d_j^0; pivot d_{j0}(0) = u_0.
    EXPECT_LT(fr[0][0].r_W.norm(), 1e-15);
    const SupportModel& s = p.support();
    const Mat3 R0 = fr[0][0].q.toRotationMatrix();
    if (s.type == SupportType::kClamp) {
      EXPECT_LT((R0 - s.q_ref.toRotationMatrix()).norm(), 1e-14);
    } else if (s.type == SupportType::kJoint) {  // the ground joint's turn of R_ref
      double c[8];
      SupportCoordinates(p, x, c);
      const Mat3 R_ref = s.q_ref.toRotationMatrix();
      EXPECT_LT((R0 - R_ref * Turn(p.scene().support.joint, R_ref, c).relative).norm(), 1e-14);
    } else {
      EXPECT_LT((s.sign * R0.col(s.axis_index) - s.u0_W).norm(), 1e-14);
    }
    for (int k = 0; k < p.num_joints(); ++k) {
      const JointSpec& js = p.scene().joints[k];
      const Mat3 RP = fr[k].back().q.toRotationMatrix(), RC = fr[k + 1][0].q.toRotationMatrix();
      const Vec3 delta = fr[k].back().r_W - fr[k + 1][0].r_W;
      if (IsTurn(js)) {  // R_C = R_P (relative turn) R_PC
        double c[8];
        JointCoordinates(p, k, x, c);
        EXPECT_LT((RP.transpose() * RC * p.scene().beams[k + 1].rotation.transpose() -
                   Turn(js, RP, c).relative)
                      .norm(),
                  1e-14);
      } else if (HasAngle(js)) {  // (13): the shared director
        const int a = js.Director("axis");
        EXPECT_LT((RC.col(a) - RP.col(a)).norm(), 1e-14);
      } else {  // (30): frames rigidly linked
        EXPECT_LT((RP.transpose() * RC - p.scene().beams[k + 1].rotation).norm(), 1e-14);
      }
      if (HasSlide(js)) {  // (30), (36): relative translation along c
        const Vec3 c = js.Flag("convected")
                           ? Vec3(RP * (p.beams()[k].q_ref.back().conjugate() * SlideAxis(js)))
                           : SlideAxis(js);
        EXPECT_LT(delta.cross(c).norm(), 1e-14);
        EXPECT_LE(delta.norm(), js.Number("bound") * (1 + 1e-15));
      } else {  // (12): positions transmitted
        EXPECT_LT(delta.norm(), 1e-15);
      }
    }
  }
}

// The lane groups (Problem::lane_group): within each beam, its elements but the first are
// interior and share the beam's section, so the greedy grouping takes floor((E - 1) / 4) groups
// of four consecutive interior elements per beam of E elements, and no group reaches across a
// beam (a joint's or a beam's first element is not interior).
TEST_P(ProblemTest, LaneGroupsAreFloorOfInteriorOverFourPerBeamAndNeverOverlap) {
  const Problem p(GetParam().scene);
  const auto& terms = p.terms();
  int expected = 0;
  for (const BeamLayout& bl : p.beams()) expected += (bl.elements - 1) / kLanes;
  int groups = 0;
  for (size_t t = 0; t < terms.size(); ++t) {
    if (!p.lane_group(t)) continue;
    ++groups;
    ASSERT_LE(t + kLanes, terms.size());
    for (int k = 0; k < kLanes; ++k) {
      const Term& e = terms[t + k];
      EXPECT_TRUE(IsInteriorElement(e)) << t << " + " << k;
      EXPECT_EQ(e.beam, terms[t].beam) << t << " + " << k;
      EXPECT_EQ(e.element, terms[t].element + k) << t << " + " << k;
      if (k > 0) EXPECT_FALSE(p.lane_group(t + k)) << "overlapping groups at " << t + k;
    }
  }
  EXPECT_EQ(groups, expected);
}

INSTANTIATE_TEST_SUITE_P(AllJointsSupportsLoads, ProblemTest, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace jb
