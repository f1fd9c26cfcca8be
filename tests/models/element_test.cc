// SPDX-License-Identifier: MIT
// Objectivity and exactness of the element strains.
#include "models/element.h"

#include <gtest/gtest.h>

#include <random>

namespace jb {
namespace {

struct Pose {
  Vec3 r;
  Quat q;
};

ElementStrains<double> Strains(Kinematics k, double h, const Pose& a, const Pose& b) {
  const double qa[4] = {a.q.w(), a.q.x(), a.q.y(), a.q.z()};
  const double qb[4] = {b.q.w(), b.q.x(), b.q.y(), b.q.z()};
  return ComputeStrains(k, h, a.r.data(), qa, b.r.data(), qb);
}

// A rigid motion (Q, c) of both nodes leaves the material strains, hence J, unchanged.
TEST(Element, StrainsAreObjective) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Kinematics k : {Kinematics::kMidpoint, Kinematics::kHelicoidal}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Pose a{Vec3(u(gen), u(gen), u(gen)), Quat::UnitRandom()};
      const Pose b{
          a.r + 0.1 * Vec3(u(gen), u(gen), u(gen)),
          (a.q * Quat(Eigen::AngleAxisd(0.3 * u(gen), Vec3(u(gen), u(gen), 1).normalized())))};
      const Quat Q = Quat::UnitRandom();
      const Vec3 c(u(gen), u(gen), u(gen));
      const Pose a2{Q * a.r + c, Q * a.q}, b2{Q * b.r + c, Q * b.q};
      const auto s1 = Strains(k, 0.1, a, b), s2 = Strains(k, 0.1, a2, b2);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(s1.kappa[i], s2.kappa[i], 1e-12);
        EXPECT_NEAR(s1.v[i], s2.v[i], 1e-12);
      }
    }
  }
}

// A helix (constant material strains kappa, v) is reproduced exactly by the helicoidal
// kinematics at any element length; the midpoint rule reproduces its curvature exactly and its
// shear/stretch to O(h^2).
TEST(Element, HelicoidalKinematicsIsExactForConstantStrain) {
  const Vec3 kappa(0.7, -0.4, 0.9), v(0.05, -0.02, 1.1);
  for (double h : {0.01, 0.3, 1.5}) {
    const Pose a{Vec3(0.1, 0.2, 0.3), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()))};
    // Exact solution of r' = R v, R' = R hat(kappa) over [0, h] by fine substeps.
    Vec3 r = a.r;
    Quat q = a.q;
    const int m = 20000;
    for (int i = 0; i < m; ++i) {
      const Quat qm = q * Quat(Eigen::AngleAxisd(0.5 * h / m * kappa.norm(), kappa.normalized()));
      r += (h / m) * (qm * v);
      q = q * Quat(Eigen::AngleAxisd(h / m * kappa.norm(), kappa.normalized()));
    }
    const auto s = Strains(Kinematics::kHelicoidal, h, a, Pose{r, q});
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.kappa[i], kappa[i], 1e-9);  // reference: 2e4 products
      EXPECT_NEAR(s.v[i], v[i], 1e-8);          // limited by the substepping reference, O((h/m)^2)
    }
  }
}

}  // namespace
}  // namespace jb
