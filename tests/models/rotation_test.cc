// SPDX-License-Identifier: MIT
// Rotation log/exp at 0, 1e-8, near the small-angle threshold and at pi - 1e-6,
// against Eigen's AngleAxis as the independent reference.
#include "models/rotation.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "models/types.h"

namespace jb {
namespace {

void ExpectLogInvertsExp(double angle, const Vec3& axis_in) {
  const Vec3 axis = axis_in.normalized();
  const Vec3 omega = angle * axis;
  double q[4];
  QuatExp(omega.data(), q);
  const Quat ref(Eigen::AngleAxisd(angle, axis));
  EXPECT_NEAR(q[0], ref.w(), 1e-15);
  EXPECT_NEAR(q[1], ref.x(), 1e-15);
  EXPECT_NEAR(q[2], ref.y(), 1e-15);
  EXPECT_NEAR(q[3], ref.z(), 1e-15);
  double back[3];
  QuatLog(q, back);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], omega[i], 1e-14 * std::max(1.0, angle));
}

TEST(Rotation, LogExpAtZero) { ExpectLogInvertsExp(0.0, Vec3(1, 2, 3)); }
TEST(Rotation, LogExpAt1em8) { ExpectLogInvertsExp(1e-8, Vec3(1, -2, 0.5)); }
TEST(Rotation, LogExpAroundThreshold) {
  for (double f : {0.5, 0.999, 1.0, 1.001, 2.0})
    ExpectLogInvertsExp(f * 2 * kSmallAngleThreshold, Vec3(0.3, 0.2, -1));
}
TEST(Rotation, LogExpNearPi) { ExpectLogInvertsExp(M_PI - 1e-6, Vec3(-1, 1, 1)); }
TEST(Rotation, LogExpGeneric) { ExpectLogInvertsExp(2.0, Vec3(0, 0, 1)); }

TEST(Rotation, LogTakesShortestRotation) {
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  const double neg[4] = {-q.w(), -q.x(), -q.y(), -q.z()};
  double w[3];
  QuatLog(neg, w);
  EXPECT_NEAR(w[0], 0.3, 1e-15);
}

// The derivative of log through the small-angle branch equals the derivative of the closed
// form just above the threshold: d(omega)/d(v) = 2 I at the identity.
TEST(Rotation, LogDerivativeContinuousAtThreshold) {
  using J = ceres::Jet<double, 3>;
  for (double s : {0.0, 0.5 * kSmallAngleThreshold, 2 * kSmallAngleThreshold}) {
    J q[4] = {J(std::sqrt(1 - s * s)), J(s, 0), J(0, 1), J(0, 2)};
    J w[3];
    QuatLog(q, w);
    EXPECT_NEAR(w[0].v[0], 2.0, 1e-10);
    EXPECT_NEAR(w[1].v[1], 2.0, 1e-10);
    EXPECT_NEAR(w[2].v[2], 2.0, 1e-10);
  }
}

TEST(Rotation, HalfRotationSquaresToTheRotation) {
  const Quat q(Eigen::AngleAxisd(2.5, Vec3(1, 1, 0).normalized()));
  const double qa[4] = {q.w(), q.x(), q.y(), q.z()};
  double h[4], hh[4];
  QuatHalf(qa, h);
  QuatMul(h, h, hh);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(hh[i], qa[i], 1e-15);
}

TEST(Rotation, RotateMatchesEigen) {
  const Quat q(Eigen::AngleAxisd(1.1, Vec3(1, -2, 3).normalized()));
  const double qa[4] = {q.w(), q.x(), q.y(), q.z()};
  const Vec3 v(0.3, -0.7, 2.0);
  Vec3 out, back;
  QuatRotate(qa, v.data(), out.data());
  EXPECT_LT((out - q * v).norm(), 1e-15);
  QuatRotateInverse(qa, out.data(), back.data());
  EXPECT_LT((back - v).norm(), 1e-15);
}

}  // namespace
}  // namespace jb
