// SPDX-License-Identifier: MIT
// `verify` must be able to fail: the model broken on purpose (models/model_breaks.h, and
// VerifyOptions::wrong_lumping in verify_test.cc), and what verify reports for each break.
//   - the pivot spring's torque with the wrong sign in the joint's analytic gradient: the
//     gradient-based default solver then solves other equations, whose solution does not
//     approach the manufactured one; verify's loads come from the law's energy, differentiated
//     automatically (LawGradient in manufactured.cc), not from that gradient. Reported: the
//     errors do not fall with N (orders far from 2), not passed.
//   - the shear terms left out of the element energy: the manufactured loads then have no
//     equilibrium; the solves diverge, the orders are far from 2, not passed.
//   - the chord retraction's curvature term left out: a term of the solvers' steps, not of the
//     discrete equations (it vanishes at a solution), so no manufactured solution can see it:
//     verify passes at order 2 with the same errors, and the break shows only in the steps.
#include "models/model_breaks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench/verify/manufactured.h"
#include "models/scene/scene_reader.h"

namespace jb {
namespace {

// Turns a break on for one scope.
class Broken {
 public:
  explicit Broken(bool ModelBreaks::*flag) : flag_(flag) { g_model_breaks.*flag_ = true; }
  ~Broken() { g_model_breaks.*flag_ = false; }

 private:
  bool ModelBreaks::*flag_;
};

VerifyResult VerifyScene(const char* file, const char* solver = "newton-rtr") {
  VerifyOptions o;
  o.elements = {8, 16, 32};
  return Verify(ReadSceneFile(std::string(JB_SOURCE_DIR "/data/scenes/") + file),
                *MakeSolver(solver), {}, o);
}

int Iterations(const VerifyResult& r) {
  int n = 0;
  for (const VerifyLevel& l : r.levels) n += l.report.iterations;
  return n;
}

// With the default solver (whose energy and gradient then disagree) and with ceres-equilibrium
// (which solves the gradient's equations alone): neither reaches the manufactured state, the
// errors stay O(0.1) at every N, and no order is near 2.
TEST(ModelBreaks, APivotTorqueOfTheWrongSignIsReportedAsAWrongOrder) {
  for (const char* solver : {"newton-rtr", "ceres-equilibrium"}) {
    SCOPED_TRACE(solver);
    const VerifyResult sound = VerifyScene("two_link_pivot.yaml", solver);
    ASSERT_TRUE(sound.passed) << sound.message;
    VerifyResult broken;
    {
      Broken b(&ModelBreaks::pivot_torque_sign);
      broken = VerifyScene("two_link_pivot.yaml", solver);
    }
    std::printf(
        "%s, pivot torque sign: orders position %.3f, rotation %.3f, joints %.3f, "
        "joint error %.2e at N = 32 (%s); sound %.3f, %.3f, %.3f, %.2e\n",
        solver, broken.order_position, broken.order_rotation, broken.order_joints,
        broken.levels.back().joint_error,
        broken.message.empty() ? "converged" : broken.message.c_str(), sound.order_position,
        sound.order_rotation, sound.order_joints, sound.levels.back().joint_error);
    EXPECT_FALSE(broken.passed);
    // A wrong order in every measure: none within 0.5 of 2.
    for (double order : {broken.order_position, broken.order_rotation, broken.order_joints})
      EXPECT_GT(std::abs(order - 2), 0.5);
    EXPECT_GT(broken.levels.back().joint_error, 1e3 * sound.levels.back().joint_error);
  }
}

// A small constant torque bias on a stiff pivot (kappa 1e4, bias 5e-6: the joint angle off by
// 5e-10, below the solves' floor 10 x tolerance, at every N): the joint error does not fall,
// and solving 100 times tighter does not move it, so it is not the solves' rounding: not
// passed, plain and extrapolated. Sound, the same scene passes.
TEST(ModelBreaks, ASmallConstantErrorOfAJointLawBelowTheFloorIsReported) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/extremes/pivot-1e04-linear.yaml");
  for (int levels : {0, 2}) {
    SCOPED_TRACE(levels);
    VerifyOptions o;
    o.extrapolate_levels = levels;
    const auto solver = MakeSolver("newton-rtr");
    const VerifyResult sound = Verify(scene, *solver, {}, o);
    EXPECT_TRUE(sound.passed) << sound.order_joints;
    g_model_breaks.pivot_torque_bias = 5e-6;
    const VerifyResult broken = Verify(scene, *solver, {}, o);
    g_model_breaks.pivot_torque_bias = 0;
    double largest = 0;
    for (const VerifyLevel& l : broken.levels) largest = std::max(largest, l.joint_error);
    std::printf("pivot torque bias 5e-6, %d levels: joint errors up to %.3e, order %.3f, %s\n",
                levels, largest, broken.order_joints, broken.passed ? "passed" : "not passed");
    // bias / kappa, plus the discretisation error where not extrapolated
    EXPECT_NEAR(broken.levels.back().joint_error, 5e-6 / 1e4, levels ? 1e-12 : 2e-10);
    EXPECT_FALSE(broken.joints_exact);
    EXPECT_FALSE(broken.passed);
  }
}

// No shear energy: nothing holds a node transversely to its neighbours' chord, so the
// manufactured loads (a distributed force with transverse components) have no equilibrium.
TEST(ModelBreaks, ShearLeftOutOfTheEnergyIsReported) {
  VerifyResult broken;
  {
    Broken b(&ModelBreaks::shear_energy);
    broken = VerifyScene("cantilever_moment.yaml");
  }
  std::printf(
      "shear energy: orders position %.3f, rotation %.3f, position error %.2e at N = 32 "
      "(%s)\n",
      broken.order_position, broken.order_rotation, broken.levels.back().position_error,
      broken.message.empty() ? "converged" : broken.message.c_str());
  EXPECT_FALSE(broken.passed);
  EXPECT_GT(std::abs(broken.order_position - 2), 0.5);
  EXPECT_GT(std::abs(broken.order_rotation - 2), 0.5);
}

TEST(ModelBreaks, TheRetractionCurvatureIsInvisibleToAManufacturedSolution) {
  const VerifyResult sound = VerifyScene("cantilever_moment.yaml");
  VerifyResult broken;
  {
    Broken b(&ModelBreaks::retraction_curvature);
    broken = VerifyScene("cantilever_moment.yaml");
  }
  std::printf(
      "retraction curvature: orders position %.3f, rotation %.3f, %d iterations "
      "(sound: %.3f, %.3f, %d iterations)\n",
      broken.order_position, broken.order_rotation, Iterations(broken), sound.order_position,
      sound.order_rotation, Iterations(sound));
  ASSERT_TRUE(sound.passed);
  EXPECT_TRUE(broken.passed) << broken.message;
  for (size_t i = 0; i < sound.levels.size(); ++i)  // the same discrete solutions
    EXPECT_NEAR(broken.levels[i].position_error, sound.levels[i].position_error,
                1e-9 * sound.levels[i].position_error + 1e-12);
  EXPECT_NE(Iterations(broken), Iterations(sound));  // the break is live: the steps changed
}

}  // namespace
}  // namespace jb
