// SPDX-License-Identifier: MIT
// The closed-form element stiffness (models/element_hessian.h, midpoint rule and helicoidal
// kinematics) against its oracle, forward differentiation of the analytic gradient
// (ElementHessianAD), to 1e-12 of the largest entry:
//   * on random states: random frames, element turns up to 1 rad, stretch and shear, anisotropic
//     sections, curved references, downstream forces and moments;
//   * at element turns near 0 (1e-9 to 1e-2 rad), on both sides of 0.2 and 1.5 rad (the old
//     thresholds of the series), 0.5 (element.h, element_gradient.h) and 2 rad
//     (element_hessian_closed_form.h), and near pi (pi - 1e-2 to pi - 1e-6);
// and the gradient and energy it returns are ElementGradient's (to 1e-13 of the largest entry);
// and four elements in the lanes of ElementHessian4 are each its own closed form (1e-13), or
// refused where a branch falls differently on them.
#include "models/element_hessian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "models/element_gradient.h"

namespace jb {
namespace {

constexpr int K = 12;

struct State {
  ElementData d;
  double r0[3], q0[4], r1[3], q1[4];
};

Vec3 RandomUnit(std::mt19937& gen) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(gen), n(gen), n(gen)).normalized();
}

void Store(const Quat& q, double* out) {
  out[0] = q.w(), out[1] = q.x(), out[2] = q.y(), out[3] = q.z();
}

// A state whose element turns by `turn` rad about a random axis, with random loads and section.
State RandomState(std::mt19937& gen, double turn, Kinematics kinematics) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 2);
  State s;
  s.d.kinematics = kinematics;
  s.d.h = 0.1 * pos(gen);
  s.d.C = Vec3(pos(gen) * 10, pos(gen) * 10, pos(gen) * 100);
  s.d.D = Vec3(pos(gen), pos(gen), pos(gen));
  s.d.u0 = Vec3(u(gen), u(gen), u(gen));
  s.d.n_W = Vec3(u(gen), u(gen), u(gen));
  s.d.M_W = Vec3(u(gen), u(gen), u(gen));
  const Quat q0(Eigen::AngleAxisd(M_PI * u(gen), RandomUnit(gen)));
  const Quat q1 = q0 * Quat(Eigen::AngleAxisd(turn, RandomUnit(gen)));
  Store(q0, s.q0);
  Store(q1, s.q1);
  const Vec3 r0(u(gen), u(gen), u(gen));
  // Along the mean director with 10 % stretch and shear.
  const Vec3 dr = s.d.h * ((q0 * Vec3::UnitZ() + q1 * Vec3::UnitZ()).normalized() +
                           0.1 * Vec3(u(gen), u(gen), u(gen)));
  for (int i = 0; i < 3; ++i) s.r0[i] = r0[i], s.r1[i] = r0[i] + dr[i];
  return s;
}

// max |H - H_ad| / max |H_ad| and the same for the gradient.
std::pair<double, double> Difference(const State& s) {
  double g[K], H[K * K], g_ad[K], H_ad[K * K], g_ref[K];
  const double e = ElementHessian(s.d, s.r0, s.q0, s.r1, s.q1, g, H);
  const double e_ad = ElementHessianAD(s.d, s.r0, s.q0, s.r1, s.q1, g_ad, H_ad);
  const double e_ref = ElementGradient(s.d, s.r0, s.q0, s.r1, s.q1, g_ref);
  EXPECT_NEAR(e, e_ref, 1e-14 * (1 + std::abs(e)));
  EXPECT_NEAR(e, e_ad, 1e-14 * (1 + std::abs(e)));
  double dh = 0, h = 0, dg = 0, gmax = 0;
  for (int i = 0; i < K * K; ++i) {
    dh = std::max(dh, std::abs(H[i] - H_ad[i]));
    h = std::max(h, std::abs(H_ad[i]));
  }
  for (int i = 0; i < K; ++i) {
    dg = std::max(dg, std::abs(g[i] - g_ad[i]));
    dg = std::max(dg, std::abs(g[i] - g_ref[i]));
    gmax = std::max(gmax, std::abs(g_ad[i]));
  }
  return {dh / h, dg / gmax};
}

class ElementHessianTest : public testing::TestWithParam<Kinematics> {};

TEST_P(ElementHessianTest, ClosedFormEqualsForwardDifferentiationOnRandomStates) {
  std::mt19937 gen(2026);
  std::uniform_real_distribution<double> turn(0, 1);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const auto [dh, dg] = Difference(RandomState(gen, turn(gen), GetParam()));
    worst = std::max(worst, dh);
    EXPECT_LT(dg, 1e-13) << k;
  }
  std::printf("random states: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST_P(ElementHessianTest, ClosedFormEqualsForwardDifferentiationNearZeroAndPi) {
  std::mt19937 gen(7);
  for (double turn : {0.0, 1e-9, 1e-6, 1e-3, 1e-2, 0.199, 0.201, 0.49, 0.51, 1.45, 1.55, 1.99, 2.01,
                      2.5, M_PI - 1e-2, M_PI - 1e-4, M_PI - 1e-6}) {
    double worst = 0;
    for (int k = 0; k < 20; ++k)
      worst = std::max(worst, Difference(RandomState(gen, turn, GetParam())).first);
    std::printf("turn %.10g rad: largest relative difference %.2e\n", turn, worst);
    EXPECT_LT(worst, 1e-12) << "turn " << turn;
  }
}

// Four elements that share a section (h, C, D, u0) but not their loads or states, in the lanes
// of ElementHessian4 (models/lanes.h), all turning by `turn` (so that every branch falls alike).
struct Group {
  State s[4];
  const ElementData* d[4];
  const double *r0[4], *q0[4], *r1[4], *q1[4];
};
Group RandomGroup(std::mt19937& gen, double turn, Kinematics kinematics) {
  Group grp;
  for (int k = 0; k < 4; ++k) {
    grp.s[k] = RandomState(gen, turn, kinematics);
    grp.s[k].d.h = grp.s[0].d.h, grp.s[k].d.C = grp.s[0].d.C, grp.s[k].d.D = grp.s[0].d.D;
    grp.s[k].d.u0 = grp.s[0].d.u0;
  }
  return grp;
}
// The lanes' inputs, pointing into grp (set where grp lives, not in a copy).
void Point(Group* grp) {
  for (int k = 0; k < 4; ++k) {
    grp->d[k] = &grp->s[k].d;
    grp->r0[k] = grp->s[k].r0, grp->q0[k] = grp->s[k].q0, grp->r1[k] = grp->s[k].r1;
    grp->q1[k] = grp->s[k].q1;
  }
}

TEST_P(ElementHessianTest, FourLanesAreEachElementsOwnClosedForm) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> random_turn(0, 1);
  std::vector<double> turns = {0.0,  1e-9, 1e-6, 1e-3,        0.49,
                               0.51, 1.99, 2.01, M_PI - 1e-2, M_PI - 1e-6};
  for (int k = 0; k < 40; ++k) turns.push_back(random_turn(gen));
  double worst_h = 0, worst_g = 0;
  for (double turn : turns) {
    Group grp = RandomGroup(gen, turn, GetParam());
    Point(&grp);
    double e[4], g[4][K], H[4][K * K], e_potential[4];
    ASSERT_TRUE(ElementPotential4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e_potential)) << turn;
    ASSERT_TRUE(ElementHessian4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e, g, H)) << turn;
    for (int k = 0; k < 4; ++k) {
      const State& s = grp.s[k];
      double g1[K], H1[K * K];
      const double e1 = ElementHessian(s.d, s.r0, s.q0, s.r1, s.q1, g1, H1);
      EXPECT_NEAR(e[k], e1, 1e-14 * (1 + std::abs(e1))) << turn;
      EXPECT_NEAR(e_potential[k], ElementPotential(s.d, s.r0, s.q0, s.r1, s.q1),
                  1e-14 * (1 + std::abs(e1)))
          << turn;
      double dh = 0, h = 0, dg = 0, gm = 0;
      for (int i = 0; i < K * K; ++i)
        dh = std::max(dh, std::abs(H[k][i] - H1[i])), h = std::max(h, std::abs(H1[i]));
      for (int i = 0; i < K; ++i)
        dg = std::max(dg, std::abs(g[k][i] - g1[i])), gm = std::max(gm, std::abs(g1[i]));
      worst_h = std::max(worst_h, dh / h);
      worst_g = std::max(worst_g, dg / gm);
    }
  }
  std::printf("four lanes against one: largest relative difference H %.2e, g %.2e\n", worst_h,
              worst_g);
  EXPECT_LT(worst_h, 1e-13);
  EXPECT_LT(worst_g, 1e-13);
}

// Lanes on both sides of a branch (the series threshold t = 0.5 of element.h, QuatLog's small
// angle), or with different sections, are refused: the caller then computes them one by one.
TEST_P(ElementHessianTest, FourLanesOnBothSidesOfABranchOrWithOtherSectionsAreRefused) {
  std::mt19937 gen(12);
  double e[4], g[4][K], H[4][K * K];
  for (auto [a, b] : {std::pair{0.49, 0.51}, std::pair{1e-9, 1e-3}}) {
    Group grp = RandomGroup(gen, a, GetParam());
    const Group other = RandomGroup(gen, b, GetParam());
    grp.s[2] = other.s[2];
    grp.s[2].d.h = grp.s[0].d.h, grp.s[2].d.C = grp.s[0].d.C, grp.s[2].d.D = grp.s[0].d.D;
    grp.s[2].d.u0 = grp.s[0].d.u0;
    Point(&grp);
    EXPECT_FALSE(ElementHessian4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e, g, H)) << a << " " << b;
    // The potential meets the series threshold of T only with the helicoidal kinematics
    // (ApplyInverseT); QuatLog's small angle with both.
    if (a < 1e-6 || GetParam() == Kinematics::kHelicoidal)
      EXPECT_FALSE(ElementPotential4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e)) << a << " " << b;
    else
      EXPECT_TRUE(ElementPotential4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e)) << a << " " << b;
  }
  Group grp = RandomGroup(gen, 0.3, GetParam());
  Point(&grp);
  EXPECT_TRUE(ElementHessian4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e, g, H));
  EXPECT_TRUE(ElementPotential4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e));
  grp.s[3].d.C[2] *= 2;
  EXPECT_FALSE(ElementHessian4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e, g, H));
  EXPECT_FALSE(ElementPotential4(grp.d, grp.r0, grp.q0, grp.r1, grp.q1, e));
}

INSTANTIATE_TEST_SUITE_P(Kinematics, ElementHessianTest,
                         testing::Values(Kinematics::kMidpoint, Kinematics::kHelicoidal),
                         [](const testing::TestParamInfo<Kinematics>& info) {
                           return info.param == Kinematics::kMidpoint ? "midpoint" : "helicoidal";
                         });

}  // namespace
}  // namespace jb
