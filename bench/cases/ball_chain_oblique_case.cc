// SPDX-License-Identifier: MIT
// Two links on an isotropic spherical (ball) joint under an oblique tip force: clamp, a first
// link of length l1 = 1 along x (d1 = z, d2 = -y, d3 = x), the second of length l2 = 1 kinked
// at the joint by R_PC = Rot(e_1, 0.5) (its `rotation`: 0.5 rad about d1 = z), the joint
// `{type: spherical, kappa: K}` with K = 1.5 (Q = K |theta|^2 / 2, theta the rotation vector in
// the parent's end frame, models/joints/spherical_joint.cc), and a tip force F = (0.3, -1.0,
// 0.5) out of every symmetry plane of the chain. The equilibrium of the joint is
// J_l^-T(theta) K theta = R_P^T m_C(0), m_C(0) the moment about the joint of the load beyond
// it; for an isotropic K, J_l^-T(theta) theta = theta, and for rigid links m_C(0) = l2 d x F
// with d = R_P exp(hat(theta)) R_PC e_3 the child's direction: K theta = R_P^T (l2 d x F), a
// 3 x 3 root (tests/bench/cases/ball_chain_oblique_test.cc). theta is normal to R_PC e_3 (a ball
// does not twist a straight link under a tip force); the kink makes all three of its
// components non-zero.
//
// The links are elastic (EI1 = EI2 = 10, GJ = 8, EA = GA = 1e3), so the joint's rotation
// converges at the midpoint rule's order 2 to the continuum's. The exact rotation is the
// shooting reference (bench/cases/reference/shooting.h) of the same scene, which crosses the
// ball through its JointModel. Error: the angle of the rotation q_J q_J,exact^-1 between the
// solved and the exact joint rotation, relative to |theta_exact|.
#include <cmath>
#include <limits>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"
#include "models/joints/joint_type.h"
#include "models/rotation.h"

namespace jb {
namespace {

class BallChainObliqueCase : public AnalyticCase {
 public:
  std::string Name() const override { return "ball-chain-oblique"; }
  std::string Description() const override {
    return "two links, kinked 0.5 rad, on an isotropic spherical joint (K |theta|^2 / 2) under a "
           "tip force out of every symmetry plane: K theta = R_P^T m_C; exact = shooting across "
           "the ball (EI = 10)";
  }
  std::string ErrorMeasure() const override {
    return "relative joint rotation error |log(q_J q_J,exact^-1)| / |theta_exact| against the "
           "shooting reference";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    s.beams = {
        cases::Beam("b1", 1.0, elements, Links(), ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", kL2, elements, Links(), Kink())};
    s.joints = {MakeJointSpec("spherical", {{"kappa", kK}})};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Force())};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const ShootingResult exact = cases::ShootingExact(problem.scene());
    if (!exact.converged || exact.joint_coordinates.size() != 1 ||
        exact.joint_coordinates[0].size() != 4)
      return std::numeric_limits<double>::infinity();
    const double* q_exact = exact.joint_coordinates[0].data();
    double q[4], q_inv[4], dq[4], dtheta[3], theta[3];
    JointCoordinates(problem, 0, x, q);
    QuatConj(q_exact, q_inv);
    QuatMul(q, q_inv, dq);
    QuatLog(dq, dtheta);
    QuatLogUnwrapped(q_exact, theta);
    return Vec3(dtheta[0], dtheta[1], dtheta[2]).norm() / Vec3(theta[0], theta[1], theta[2]).norm();
  }

 private:
  static constexpr double kL2 = 1.0, kK = 1.5, kEI = 10.0, kGJ = 8.0, kEA = 1e3, kKink = 0.5;
  static Vec3 Force() { return Vec3(0.3, -1.0, 0.5); }
  static Section Links() { return cases::IsoSection(kEA, kEA, kEI, kGJ); }
  static Mat3 Kink() { return Eigen::AngleAxisd(kKink, Vec3::UnitX()).toRotationMatrix(); }
};

}  // namespace

void AddBallChainObliqueCases(CaseList* cases) {
  cases->push_back(std::make_unique<BallChainObliqueCase>());
}

}  // namespace jb
