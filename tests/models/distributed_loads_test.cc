// SPDX-License-Identifier: MIT
// Distributed loads (models/load_lumping.h, docs/scenes.md#loadsj): the consistent lumping's
// moments against exact integrals, the scene keys, and solves against independent references:
//   - a uniform moment density m a on a straight cantilever with an isotropic section
//     (EI1 = EI2 = GJ = EI), a about any fixed axis: the moment carried at s is m (L - s) a,
//     the curvature k = m (L - s) a / EI stays parallel to a, so R(s) = exp(theta(s) a^) R(0)
//     with theta(s) = m (L s - s^2 / 2) / EI and r(s) = int_0^s R d3 (no force: no stretch,
//     no shear); in a plane (a normal to the beam) this is the planar closed form;
//   - a polynomial dead force density in 3D against the shooting reference (GSL rk8pd, which
//     integrates the density itself, without any lumping);
// each at order 2, and at order 4 with Richardson extrapolation (the even error expansion).
#include <gtest/gtest.h>

#include <cmath>

#include "bench/cases/reference/shooting.h"
#include "models/load_lumping.h"
#include "models/problem.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "solvers/analyses/extrapolation.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

LoadSpec Polynomial(LoadType type, int beam, std::vector<Vec3> c) {
  LoadSpec l;
  l.type = type;
  l.beam = beam;
  l.value_W = c[0];
  l.polynomial_W = std::move(c);
  return l;
}

TEST(DistributedLoads, LumpingReproducesTheForceAndItsFirstMomentExactly) {
  // d(s) = c0 + c1 xi + c2 xi^2 + c3 xi^3, xi = s / l, on l = 1.7 with 5 elements. The hat
  // functions sum to 1 and sum_n s_n phi_n = s, so sum D_n = int d and sum s_n D_n = int s d.
  const double l = 1.7;
  const std::vector<Vec3> c = {Vec3(1, -2, 0.5), Vec3(0.3, 4, -1), Vec3(-2, 1, 0), Vec3(1, 1, 3)};
  const LoadSpec load = Polynomial(LoadType::kDistributedForce, 0, c);
  const std::vector<Vec3> D = LumpedDensity(load, l, 5);
  ASSERT_EQ(D.size(), 6u);
  Vec3 total = Vec3::Zero(), first = Vec3::Zero(), exact_total = Vec3::Zero(),
       exact_first = Vec3::Zero();
  for (int n = 0; n <= 5; ++n) {
    total += D[n];
    first += (n * l / 5) * D[n];
  }
  for (size_t k = 0; k < c.size(); ++k) {  // int_0^l xi^k ds = l/(k+1), int s xi^k = l^2/(k+2)
    exact_total += c[k] * l / (k + 1.0);
    exact_first += c[k] * l * l / (k + 2.0);
  }
  EXPECT_LT((total - exact_total).norm(), 1e-14 * exact_total.norm());
  EXPECT_LT((first - exact_first).norm(), 1e-14 * exact_first.norm());
  // A constant density: the trapezoidal h/2, h, ..., h/2.
  LoadSpec constant;
  constant.type = LoadType::kDistributedForce;
  constant.value_W = Vec3(0, -3, 0);
  const std::vector<Vec3> T = LumpedDensity(constant, 2.0, 4);  // h = 0.5
  EXPECT_EQ(T[0], Vec3(0, -0.75, 0));
  EXPECT_EQ(T[2], Vec3(0, -1.5, 0));
  EXPECT_EQ(T[4], Vec3(0, -0.75, 0));
}

// exp(theta a^) by Rodrigues.
Mat3 Rot(const Vec3& a, double theta) { return Eigen::AngleAxisd(theta, a).toRotationMatrix(); }

struct MomentCase {
  Vec3 axis;  // unit
  double m, EI;
  double Theta(double s) const { return m * (s - s * s / 2) / EI; }  // L = 1
  // r(s) = int_0^s exp(theta a^) e_x ds by composite Simpson, 4000 intervals (error ~1e-15).
  Vec3 Position(double s) const {
    const int n = 4000;
    const double h = s / n;
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * Rot(axis, Theta(i * h)) * Vec3::UnitX();
    }
    return sum * h / 3;
  }
};

Scene MomentScene(const MomentCase& c, int elements) {
  Scene s = testing::Chain(1, elements, testing::IsoSection(1e3, 1e3, c.EI, c.EI));
  LoadSpec l;
  l.type = LoadType::kDistributedMoment;
  l.beam = 0;
  l.value_W = c.m * c.axis;
  s.loads = {l};
  return s;
}

double Order(double coarse, double fine) { return std::log2(coarse / fine); }

void ExpectMomentDensityOrders(const MomentCase& c) {
  const std::unique_ptr<Solver> solver = MakeSolver("newton-rtr");
  SolverOptions o;
  o.tolerance = 1e-13;
  const Mat3 R0 = testing::Chain(1, 1, Section()).beams[0].rotation;
  const Vec3 r_exact = c.Position(1.0);
  const Mat3 R_exact = Rot(c.axis, c.Theta(1.0)) * R0;
  std::vector<double> position, rotation, extrapolated;
  for (int N : {8, 16, 32}) {
    const Scene scene = MomentScene(c, N);
    const Problem p(scene);
    VecX x = p.x_ref();
    const Report r = solver->Solve(p, o, &x);
    ASSERT_TRUE(r.converged()) << N << ": " << r.message;
    const NodeFrame tip = NodeFrames(p, x)[0][N];
    position.push_back((tip.r_W - r_exact).norm());
    rotation.push_back(Eigen::AngleAxisd(tip.q.toRotationMatrix() * R_exact.transpose()).angle());
    const ExtrapolationResult e = SolveExtrapolated(scene, {}, *solver, o);
    ASSERT_TRUE(e.converged()) << N;
    extrapolated.push_back((e.beams[0].tip_position - r_exact).norm());
  }
  for (size_t i = 0; i < position.size(); ++i)
    std::printf("N = %d: tip position error %.3e, rotation %.3e, extrapolated %.3e\n", 8 << i,
                position[i], rotation[i], extrapolated[i]);
  EXPECT_NEAR(Order(position[1], position[2]), 2.0, 0.05);
  // The tip rotation is exact at every N: each element's curvature is its moment m (L - s_e) / EI
  // at its midpoint s_e (the lumped moments beyond it sum to exactly that), and the midpoint rule
  // integrates the linear curvature exactly: theta(L) = sum_e h m (L - s_e) / EI.
  for (double e : rotation) EXPECT_LT(e, 1e-13);
  EXPECT_NEAR(Order(extrapolated[1], extrapolated[2]), 4.0, 0.2);
  EXPECT_LT(position[2], 1e-3);
}

TEST(DistributedLoads, UniformMomentInThePlaneAtOrderTwoAndFour) {
  // Bending about z, the axis normal to the beam (along x): the planar closed form, theta(L) =
  // m L^2 / (2 EI) = 1 rad.
  ExpectMomentDensityOrders({Vec3::UnitZ(), 2.0, 1.0});
}

TEST(DistributedLoads, UniformMomentAboutAnObliqueAxis) {
  // A 3D state: bending and torsion together, the centreline a helix-like curve about a.
  ExpectMomentDensityOrders({Vec3(0.3, 0.5, 0.8).normalized(), 2.0, 1.0});
}

TEST(DistributedLoads, PolynomialForceAgainstShootingAtOrderTwoAndFour) {
  const std::vector<Vec3> c = {Vec3(0, -1, 0.2), Vec3(0.3, 0.5, 0), Vec3(0, -0.8, 0.4)};
  const auto scene_at = [&](int N) {
    Scene s = testing::Chain(1, N, testing::IsoSection(200, 100, 1.0, 0.7));
    s.loads = {Polynomial(LoadType::kDistributedForce, 0, c),
               testing::Load(LoadType::kTipForce, 0, Vec3(0, 0, -0.3))};
    return s;
  };
  const ShootingResult ref = SolveByShooting(scene_at(1), {});
  ASSERT_TRUE(ref.converged) << ref.message;
  const Vec3 r_exact = ref.beams[0].tip_position_W;
  ASSERT_GT((r_exact - Vec3::UnitX()).norm(), 0.1);  // a large deflection, not a linear one
  const std::unique_ptr<Solver> solver = MakeSolver("newton-rtr");
  SolverOptions o;
  o.tolerance = 1e-13;
  std::vector<double> error, extrapolated;
  for (int N : {8, 16, 32}) {
    const Problem p(scene_at(N));
    VecX x = p.x_ref();
    ASSERT_TRUE(solver->Solve(p, o, &x).converged()) << N;
    error.push_back((NodeFrames(p, x)[0][N].r_W - r_exact).norm());
    const ExtrapolationResult e = SolveExtrapolated(scene_at(N), {}, *solver, o);
    ASSERT_TRUE(e.converged()) << N;
    extrapolated.push_back((e.beams[0].tip_position - r_exact).norm());
    std::printf("N = %d: tip error %.3e, extrapolated %.3e\n", N, error.back(),
                extrapolated.back());
  }
  EXPECT_NEAR(Order(error[1], error[2]), 2.0, 0.05);
  EXPECT_NEAR(Order(extrapolated[1], extrapolated[2]), 4.0, 0.2);
}

TEST(DistributedLoads, SceneKeys) {
  const std::string head =
      "name: d\nbeams:\n  - {id: b1, length: 2, elements: 4, section: {EA: 1, GA: 1, EI: 1, "
      "GJ: 1}}\nloads:\n";
  const Scene s = ReadSceneString(
      head +
          "  - {type: distributed_force, beam: b1, polynomial: [[0, -1, 0], [0, 0.5, 0]]}\n"
          "  - {type: distributed_moment, beam: b1, value: [0, 0, 0.2]}\n",
      "d.yaml");
  ASSERT_EQ(s.loads.size(), 2u);
  ASSERT_EQ(s.loads[0].polynomial_W.size(), 2u);
  EXPECT_EQ(s.loads[0].polynomial_W[1], Vec3(0, 0.5, 0));
  EXPECT_EQ(DensityAt(s.loads[0], 0.5), Vec3(0, -0.75, 0));
  EXPECT_EQ(s.loads[1].type, LoadType::kDistributedMoment);
  EXPECT_EQ(DensityAt(s.loads[1], 0.9), Vec3(0, 0, 0.2));
  const auto expect_error = [&](const std::string& load, const std::string& key,
                                const std::string& fragment) {
    try {
      ReadSceneString(head + load, "d.yaml");
      ADD_FAILURE() << "no error for " << load;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("  - {type: tip_force, beam: b1, polynomial: [[0, 1, 0]]}\n", "loads[0].polynomial",
               "only a distributed");
  expect_error(
      "  - {type: distributed_force, beam: b1, value: [0, 1, 0], polynomial: [[0, 1, 0]]}\n",
      "loads[0].polynomial", "one of them");
  expect_error("  - {type: distributed_force, beam: b1, polynomial: []}\n", "loads[0].polynomial",
               "non-empty");
  expect_error("  - {type: distributed_moment, beam: b1, polynomial: [[0, 1]]}\n",
               "loads[0].polynomial[0]", "3-vector");
  expect_error("  - {type: distributed_force, beam: b1}\n", "loads[0].value", "polynomial");
}

TEST(DistributedLoads, TheShootingReferenceRefusesMomentDensities) {
  Scene s = MomentScene({Vec3::UnitZ(), 1.0, 1.0}, 4);
  const ShootingResult r = SolveByShooting(s, {});
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("distributed_moment"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace jb
