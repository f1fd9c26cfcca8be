// SPDX-License-Identifier: MIT
// Rotations at the edge of what the discretisation represents (the rotation log near
// pi, quaternion sign flips over several turns). The element energy uses the log of the
// relative rotation of its nodes, whose branch cut is at pi; a conservative end moment does
// work through the sum of the element rotations.
//   * A roll-up of 4 (1 - 1e-3) turns on 8 elements: each element turns by 0.999 pi, 1e-3 pi
//     short of the cut. Every solver with its default options reaches the discrete solution,
//     known in closed form: n = 0 and the curvature is M / EI in every element, so each element
//     turns by theta = M h / EI. Helicoidal: the nodes lie on the circle of radius EI / M.
//     Midpoint: each chord is h d_3 of the element's midpoint rotation, so node n is
//     h sum_{k<n} (cos (k + 1/2) theta, sin (k + 1/2) theta, 0), a regular polygon of side h.
//   * Four full turns on 32 elements, solved: the nodal quaternions change sign along the beam
//     (w < 0 for turn angles in (pi, 3 pi) mod 4 pi). Flipping the sign of any of them (the same
//     rotation) changes neither J_0 nor its tangent gradient nor the tangent stiffness, and a
//     solve started from the flipped state stays at the same nodes.
#include <gtest/gtest.h>

#include <cmath>

#include "models/energy_model.h"
#include "models/tangent_model.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

Scene RollUp(int elements, double turns, Kinematics kin) {
  Scene s;
  s.name = "roll-up";
  BeamSpec b;
  b.id = "b1";
  b.length = 1.0;
  b.elements = elements;
  b.section.EA = b.section.GA1 = b.section.GA2 = 1e4;
  b.section.EI1 = b.section.EI2 = b.section.GJ = 1.0;
  b.rotation = FrameFromDirectionNormal(Vec3::UnitX(), Vec3::UnitY());
  s.beams = {b};
  LoadSpec m;
  m.type = LoadType::kTipMoment;
  m.beam = 0;
  m.value_W = Vec3(0, 0, 2 * M_PI * turns);
  s.loads = {m};
  s.kinematics = kin;
  return s;
}

TEST(RotationExtremes, ElementsTurnedWithinOneThousandthOfPi) {
  const int N = 8;
  const double turns = 4 * (1 - 1e-3), M = 2 * M_PI * turns, h = 1.0 / N, theta = M * h;
  ASSERT_NEAR(theta, 0.999 * M_PI, 1e-12);
  for (Kinematics kin : {Kinematics::kMidpoint, Kinematics::kHelicoidal}) {
    const Problem p(RollUp(N, turns, kin));
    std::vector<Vec3> exact(N + 1, Vec3::Zero());
    for (int n = 1; n <= N; ++n) {
      if (kin == Kinematics::kHelicoidal)
        exact[n] = Vec3(std::sin(M * n * h), 1 - std::cos(M * n * h), 0) / M;
      else
        exact[n] =
            exact[n - 1] + h * Vec3(std::cos((n - 0.5) * theta), std::sin((n - 0.5) * theta), 0);
    }
    for (const std::string& name : SolverNames()) {
      VecX x = p.x_ref();
      const Report r = MakeSolver(name)->Solve(p, SolverOptions{}, &x);
      ASSERT_TRUE(r.converged()) << name << "\n" << r.FullReport();
      EXPECT_EQ(r.negative_eigenvalues, 0) << name;
      const auto frames = NodeFrames(p, x);
      for (int n = 0; n <= N; ++n)
        EXPECT_LE((frames[0][n].r_W - exact[n]).norm(), 1e-8)
            << name << " kinematics " << int(kin) << " node " << n;
    }
  }
}

TEST(RotationExtremes, QuaternionSignIsIrrelevantOverFourTurns) {
  for (Kinematics kin : {Kinematics::kMidpoint, Kinematics::kHelicoidal}) {
    const Problem p(RollUp(32, 4.0, kin));
    VecX x = p.x_ref();
    ASSERT_TRUE(MakeSolver("newton-rtr")->Solve(p, SolverOptions{}, &x).converged());
    VecX flipped = x;
    int negative_w = 0, flips = 0, k = 0;
    for (const Block& b : p.blocks()) {
      if (b.kind != BlockKind::kQuaternion) continue;
      negative_w += x[b.offset] < 0;
      if (k++ % 3 == 1) {  // every third node, on both signs of w
        flipped.segment<4>(b.offset) *= -1;
        ++flips;
      }
    }
    ASSERT_GE(negative_w, 8) << "the turns should give nodal quaternions with w < 0";
    ASSERT_GE(flips, 8);
    const TangentModel t(p);
    VecX g0, g1;
    SparseMatrix H0, H1;
    const double e0 = t.Assemble(x, &g0, &H0), e1 = t.Assemble(flipped, &g1, &H1);
    EXPECT_NEAR(e1, e0, 1e-12 * std::abs(e0));
    EXPECT_NEAR(EnergyModel(p).Energy(flipped), e0, 1e-12 * std::abs(e0));
    EXPECT_LE((g1 - g0).norm(), 1e-12 * std::max(1.0, std::abs(e0)));
    EXPECT_LE(SparseMatrix(H1 - H0).norm(), 1e-10 * H0.norm());
    VecX y = flipped;
    const Report r = MakeSolver("newton-rtr")->Solve(p, SolverOptions{}, &y);
    ASSERT_TRUE(r.converged()) << r.FullReport();
    const auto a = NodeFrames(p, x), b = NodeFrames(p, y);
    for (size_t n = 0; n < a[0].size(); ++n)
      EXPECT_LE((a[0][n].r_W - b[0][n].r_W).norm(), 1e-10) << n;
  }
}

}  // namespace
}  // namespace jb
