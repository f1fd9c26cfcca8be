// SPDX-License-Identifier: MIT
// Unit quaternions q = (w, x, y, z) for director frames, templated on the scalar so that
// ceres::Jet differentiates them. q represents R_WB with d_j = R_WB e_j (models/types.h).
//
// Singular branches: log and exp switch to Taylor series below
// kSmallAngleThreshold of the rotation angle's sine/angle; log takes the shortest rotation
// (w >= 0), so log is discontinuous only at the angle pi, where both signs are valid.
#pragma once

#include <cmath>

#include "models/types.h"

namespace jb {

// Below this |v| (log) or angle (exp) the series replace the closed forms. The truncated terms
// are O(t^4) relative, i.e. below 1e-24 at the threshold.
inline constexpr double kSmallAngleThreshold = 1e-6;

// The components (w, x, y, z) of an Eigen quaternion, the layout of the nodes' and rotation
// blocks' ambient coordinates.
inline void QuatToArray(const Quat& q, double* out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

template <typename T>
inline void QuatMul(const T* a, const T* b, T* out) {
  const T w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  const T x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  const T y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  const T z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  out[0] = w;
  out[1] = x;
  out[2] = y;
  out[3] = z;
}

template <typename T>
inline void QuatConj(const T* q, T* out) {
  out[0] = q[0];
  out[1] = -q[1];
  out[2] = -q[2];
  out[3] = -q[3];
}

template <typename T>
inline void QuatNormalize(const T* q, T* out) {
  using std::sqrt;
  const T n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) out[i] = q[i] / n;
}

template <typename T>
inline void Cross(const T* a, const T* b, T* out) {
  const T x = a[1] * b[2] - a[2] * b[1];
  const T y = a[2] * b[0] - a[0] * b[2];
  const T z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}

template <typename T>
inline T Dot3(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// out = R(q) v for a unit quaternion q.
template <typename T>
inline void QuatRotate(const T* q, const T* v, T* out) {
  // v + 2 w (u x v) + 2 u x (u x v), u the vector part.
  const T u[3] = {q[1], q[2], q[3]};
  T t[3];
  Cross(u, v, t);
  for (int i = 0; i < 3; ++i) t[i] = T(2) * t[i];
  T ut[3];
  Cross(u, t, ut);
  for (int i = 0; i < 3; ++i) out[i] = v[i] + q[0] * t[i] + ut[i];
}

// out = R(q)^T v.
template <typename T>
inline void QuatRotateInverse(const T* q, const T* v, T* out) {
  T qc[4];
  QuatConj(q, qc);
  QuatRotate(qc, v, out);
}

// Rotation vector (axial vector of log R) of a unit quaternion, angle in [0, pi].
template <typename T>
inline void QuatLog(const T* q_in, T* omega) {
  using std::atan2;
  using std::sqrt;
  T q[4] = {q_in[0], q_in[1], q_in[2], q_in[3]};
  if (q[0] < T(0))
    for (int i = 0; i < 4; ++i) q[i] = -q[i];
  const T s2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  T factor;  // angle / |v|
  if (s2 < T(kSmallAngleThreshold * kSmallAngleThreshold)) {
    // 2 atan2(s, w) / s = (2 / w) (1 - s^2 / (3 w^2) + O(s^4)).
    factor = T(2) / q[0] * (T(1) - s2 / (T(3) * q[0] * q[0]));
  } else {
    const T s = sqrt(s2);
    factor = T(2) * atan2(s, q[0]) / s;
  }
  for (int i = 0; i < 3; ++i) omega[i] = factor * q[i + 1];
}

// Unit quaternion of the rotation vector omega (angle |omega| about omega / |omega|).
template <typename T>
inline void QuatExp(const T* omega, T* q) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T t2 = Dot3(omega, omega);
  T c, f;  // cos(t/2), sin(t/2)/t
  if (t2 < T(kSmallAngleThreshold * kSmallAngleThreshold)) {
    c = T(1) - t2 / T(8);
    f = T(0.5) - t2 / T(48);
  } else {
    const T t = sqrt(t2);
    c = cos(t / T(2));
    f = sin(t / T(2)) / t;
  }
  q[0] = c;
  for (int i = 0; i < 3; ++i) q[i + 1] = f * omega[i];
}

// Quaternion of the rotation by `angle` about the unit axis e_k of the frame (k in 0..2).
template <typename T>
inline void QuatAboutAxis(int k, const T& angle, T* q) {
  using std::cos;
  using std::sin;
  q[0] = cos(angle / T(2));
  q[1] = q[2] = q[3] = T(0);
  q[k + 1] = sin(angle / T(2));
}

// Square root of the rotation (half the angle, same axis) for w >= 0: normalise (1 + w, v).
// No branch: 1 + w >= 1.
template <typename T>
inline void QuatHalf(const T* q, T* half) {
  const T h[4] = {T(1) + q[0], q[1], q[2], q[3]};
  QuatNormalize(h, half);
}

// Rotation vector of a unit quaternion without the shortest-rotation flip of QuatLog: the angle
// 2 atan2(|v|, w) lies in [0, 2 pi), so q and -q (one rotation) give vectors a turn apart. It is
// continuous on the unit sphere except at q = -1: the accumulated rotation of a joint whose
// quaternion starts at the identity and moves continuously.
template <typename T>
inline void QuatLogUnwrapped(const T* q, T* theta) {
  using std::atan2;
  using std::sqrt;
  const T s2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  T factor;  // angle / |v|
  if (s2 < T(kSmallAngleThreshold * kSmallAngleThreshold) && q[0] > T(0)) {
    factor = T(2) / q[0] * (T(1) - s2 / (T(3) * q[0] * q[0]));
  } else {
    const T s = sqrt(s2);
    factor = T(2) * atan2(s, q[0]) / s;
  }
  for (int i = 0; i < 3; ++i) theta[i] = factor * q[i + 1];
}

// out = J_l(theta)^{-T} g, with J_l^{-1}(theta) = I - hat(theta)/2 + c(t) hat(theta)^2,
// c(t) = 1/t^2 - (1 + cos t) / (2 t sin t), t = |theta|: the left Jacobian of SO(3),
// log(exp(omega) exp(theta)) = theta + J_l^{-1}(theta) omega + O(omega^2). Hence, for a function
// f of theta = log q, g = grad_theta f gives grad_omega f = J_l^{-T} g under q <- exp(omega) q.
// Series c = 1/12 + t^2/720 + t^4/30240 below t = 1e-2 (truncation below 1e-17 relative).
template <typename T>
inline void LeftJacobianInverseTranspose(const T* theta, const T* g, T* out) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T t2 = Dot3(theta, theta);
  T c;
  if (t2 < T(1e-4)) {
    c = T(1.0 / 12) + t2 / T(720) + t2 * t2 / T(30240);
  } else {
    const T t = sqrt(t2);
    c = T(1) / t2 - (T(1) + cos(t)) / (T(2) * t * sin(t));
  }
  T a[3], b[3];
  Cross(theta, g, a);
  Cross(theta, a, b);
  for (int i = 0; i < 3; ++i) out[i] = g[i] + T(0.5) * a[i] + c * b[i];
}

}  // namespace jb
