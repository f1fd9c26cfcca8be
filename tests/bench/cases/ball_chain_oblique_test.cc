// SPDX-License-Identifier: MIT
// The case ball-chain-oblique (bench/cases/ball_chain_oblique_case.cc) and its reference, the
// shooting across a spherical joint (bench/cases/reference/shooting.h):
//   * for stiff links the shooting's joint rotation is the root of the rigid-link equilibrium
//     K theta = R_P^T (l2 d x F), d = R_P exp(hat(theta)) R_PC e_3 (a 3 x 3 Newton root, with
//     no code of the shooting or of the joint model), its base moment the moment of F about the
//     clamp, and every solver of the discrete problem finds the same rotation;
//   * the case's observed order over N = 8..64 (the summary's least-squares fit,
//     bench/harness/summary.h) is 2 for every solver.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_scenes.h"
#include "bench/harness/summary.h"
#include "models/joints/joint_model.h"
#include "models/problem.h"
#include "solvers/solver.h"

namespace jb {
namespace {

constexpr double kK = 1.5, kL1 = 1.0, kL2 = 1.0, kKink = 0.5;
const Vec3 kForce(0.3, -1.0, 0.5);

Mat3 ParentFrame() { return ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ()); }
Mat3 Kink() { return Eigen::AngleAxisd(kKink, Vec3::UnitX()).toRotationMatrix(); }  // R_PC

Mat3 Exp(const Vec3& theta) {
  const double t = theta.norm();
  return t == 0 ? Mat3::Identity() : Eigen::AngleAxisd(t, theta / t).toRotationMatrix();
}

// K theta - R_P^T (l2 d x F) for a rigid child of direction d = R_P exp(hat(theta)) R_PC e_3.
Vec3 RigidResidual(const Vec3& theta) {
  const Mat3 R_P = ParentFrame();
  const Vec3 d = R_P * Exp(theta) * Kink() * Vec3::UnitZ();
  return kK * theta - R_P.transpose() * (kL2 * d.cross(kForce));
}

Vec3 RigidRotation() {
  Vec3 theta = Vec3::Zero();
  for (int it = 0; it < 50; ++it) {
    Mat3 J;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = 1e-7 * Vec3::Unit(k);
      J.col(k) = (RigidResidual(theta + e) - RigidResidual(theta - e)) / 2e-7;
    }
    const Vec3 step = J.lu().solve(RigidResidual(theta));
    theta -= step;
    if (step.norm() < 1e-15) break;
  }
  return theta;
}

// The case's scene with stiff links.
Scene StiffScene(int elements, double stiffness) {
  Scene s = MakeCase("ball-chain-oblique")->BuildScene(elements);
  for (BeamSpec& b : s.beams)
    b.section = cases::IsoSection(stiffness, stiffness, stiffness, stiffness);
  return s;
}

Vec3 RotationOf(const std::vector<NamedValue>& state) {
  Vec3 theta = Vec3::Constant(std::nan(""));
  for (const NamedValue& v : state)
    for (int c = 0; c < 3; ++c)
      if (v.name == "rotation_" + std::to_string(c + 1)) theta[c] = v.value;
  return theta;
}

TEST(BallChainOblique, ShootingOfStiffLinksIsTheRigidRoot) {
  const Vec3 rigid = RigidRotation();
  ASSERT_LT(RigidResidual(rigid).norm(), 1e-14);
  // Out of every symmetry plane, kinked: all three components of the rotation are large (a
  // ball does not twist a straight link under a tip force, theta . R_PC e_3 = 0).
  EXPECT_GT(rigid.cwiseAbs().minCoeff(), 0.05) << rigid.transpose();
  const ShootingResult r = SolveByShooting(StiffScene(4, 1e9), ShootingOptions{});
  ASSERT_TRUE(r.converged) << r.BriefReport();
  ASSERT_EQ(r.joint_states.size(), 1u);
  const Vec3 theta = RotationOf(r.joint_states[0]);
  std::printf("[ball rigid] theta %.12f %.12f %.12f, shooting %.12f %.12f %.12f, %d iterations\n",
              rigid[0], rigid[1], rigid[2], theta[0], theta[1], theta[2], r.iterations);
  EXPECT_LT((theta - rigid).norm(), 1e-7);
  // No angle or slide: the contract's 0.
  EXPECT_EQ(r.joint_angles[0], 0.0);
  EXPECT_EQ(r.joint_slides[0], 0.0);
  // The ambient coordinates are the unit quaternion exp(theta).
  ASSERT_EQ(r.joint_coordinates[0].size(), 4u);
  const Quat q(r.joint_coordinates[0][0], r.joint_coordinates[0][1], r.joint_coordinates[0][2],
               r.joint_coordinates[0][3]);
  EXPECT_LT((q.toRotationMatrix() - Exp(rigid)).norm(), 1e-7);
  // The base moment is the moment of F about the clamp at the rigid tip.
  const Vec3 tip = kL1 * Vec3::UnitX() + kL2 * ParentFrame() * Exp(rigid) * Kink() * Vec3::UnitZ();
  EXPECT_LT((r.base_moment_W - tip.cross(kForce)).norm(), 1e-7);
  EXPECT_LT((r.beams[1].tip_position_W - tip).norm(), 1e-7);
  // Every solver of the discrete problem: the same rotation (stiff links, no mesh error).
  for (const std::string& name : SolverNames()) {
    const Problem p(StiffScene(4, 1e8));
    VecX x = p.x_ref();
    SolverOptions o;
    o.tolerance = 1e-10;
    const Report rep = MakeSolver(name)->Solve(p, o, &x);
    ASSERT_TRUE(rep.converged()) << name << ": " << rep.FullReport();
    double c[4];
    JointCoordinates(p, 0, x, c);
    const Quat qs(c[0], c[1], c[2], c[3]);
    EXPECT_LT((qs.toRotationMatrix() - Exp(rigid)).norm(), 1e-6) << name;
  }
}

TEST(BallChainOblique, ObservedOrderIsTwoForEverySolver) {
  const auto c = MakeCase("ball-chain-oblique");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->ExpectedOrder(), 2.0);
  std::vector<RunRow> rows;
  for (const std::string& name : SolverNames()) {
    const auto solver = MakeSolver(name);
    for (int n : {8, 16, 32, 64}) {
      SolverOptions o;
      o.tolerance = 1e-10;
      const CaseOutcome out = c->Run(*solver, o, n);
      ASSERT_TRUE(out.applicable) << name << ": " << out.report.message;
      ASSERT_TRUE(out.report.converged())
          << name << " N = " << n << ": " << out.report.FullReport();
      RunRow row;
      row.case_name = c->Name();
      row.solver = name;
      row.elements = n;
      row.tolerance = o.tolerance;
      row.status = "converged";
      row.error = out.error;
      row.index = static_cast<int>(rows.size());
      rows.push_back(row);
      std::printf("[ball-chain-oblique %s N=%d] error %.4e\n", name.c_str(), n, out.error);
    }
    const OrderEstimate e = ObservedOrder(rows, c->Name(), name);
    std::printf("[ball-chain-oblique %s] observed order %.3f over %d meshes\n", name.c_str(),
                e.order, e.points);
    EXPECT_EQ(e.status, OrderEstimate::Status::kFitted) << name;
    EXPECT_EQ(e.points, 4) << name;
    EXPECT_NEAR(e.order, 2.0, 0.05) << name;
  }
}

}  // namespace
}  // namespace jb
