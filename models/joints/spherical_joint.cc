// SPDX-License-Identifier: MIT
// The spherical (ball) joint, scene `{type: spherical, kappa: K}` or `kappa: [K1, K2, K3]`:
// positions continuous, the child turned by any rotation relative to the parent's end frame,
//   R_C = R_P exp(hat(theta)) R_PC,   r_C = r_P,
// theta in R^3 the rotation vector in the parent's end frame (components on its directors).
// The unknown is one rotation block, the unit quaternion q_J = exp(theta) (models/joints/
// joint_model.h), theta = log q_J accumulated up to |theta| < 2 pi (QuatLogUnwrapped). The
// child's `rotation` R_1 = R_PC^T only sets its reference frame: no director is kept.
//
// Spring: Q = 1/2 sum_i K_i theta_i^2, K_i >= 0 (K = 0: a free ball; one K: isotropic). The work
// of a transmitted conservative moment M is M . theta_W with theta_W = R_P theta, the
// accumulated rotation vector, as for a pivot (phi R_P e_axis); with m = R_P^T M,
//   Potential = 1/2 theta^T K theta - m . theta.
// Tangent map, q_J <- exp(omega) q_J (omega in the parent's end frame), q <- exp(omega) q for
// the nodes (spatial): R_C = R_P exp(hat(omega)) R_J R_PC, so
//   omega_C = omega_P + R_P omega,  dr_C = dr_P;
//   PullBack:  g_omega_P = mu_C, g_omega = R_P^T mu_C.
// Gradient: d theta = J_l^{-1}(theta) omega (models/rotation.h), and m = R_P^T M turns with
// omega_P (dm = -R_P^T (omega_P x M)), so
//   g_omega = J_l^{-T}(theta) (K theta - m),   g_omega_P = M x theta_W.
// For an isotropic K, J_l^{-T} theta = theta: g_omega = K theta - m at m = 0.
// Squares: 1/2 sum K_i (theta_i - m_i/K_i)^2 = 1/2 theta^T K theta - m . theta +
// sum m_i^2 / (2 K_i), and sum m_i^2 / K_i = |M|^2 / K_min - sum m_i^2 (1/K_min - 1/K_i), the
// last a sum of squares, so with r_i = sqrt(K_i) (theta_i - m_i/K_i), r_{3+i} = m_i
// sqrt(1/K_min - 1/K_i):  Potential = 1/2 |r|^2 - |M|^2 / (2 K_min). Without a moment r_i =
// sqrt(K_i) theta_i. Not a sum of squares (unbounded below) when a moment is transmitted and
// some K_i = 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/rotation.h"

namespace jb {
namespace {

class SphericalJoint : public JointModelT<SphericalJoint> {
 public:
  SphericalJoint(const Vec3& K, const Quat& q_PC) : K_(K) {
    q_PC_[0] = q_PC.w();
    q_PC_[1] = q_PC.x();
    q_PC_[2] = q_PC.y();
    q_PC_[3] = q_PC.z();
  }

  int NumCoordinates() const override { return 1; }
  CoordinateKind Kind(int) const override { return CoordinateKind::kRotation; }
  std::string CoordinateName(int) const override { return "rotation"; }
  double LowerBound(int) const override { return -std::numeric_limits<double>::infinity(); }
  double UpperBound(int) const override { return std::numeric_limits<double>::infinity(); }

  template <typename T>
  void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C) const {
    const T q_PC[4] = {T(q_PC_[0]), T(q_PC_[1]), T(q_PC_[2]), T(q_PC_[3])};
    T q_PJ[4];
    QuatMul(q_P, coords, q_PJ);
    QuatMul(q_PJ, q_PC, q_C);
    for (int i = 0; i < 3; ++i) r_C[i] = r_P[i];
  }

  template <typename T>
  T PotentialT(const T* q_P, const T* coords, const TransmittedLoad& load) const {
    T theta[3], m[3];
    QuatLogUnwrapped(coords, theta);
    ParentMoment(q_P, load, m);
    T e = T(0);
    for (int i = 0; i < 3; ++i) e += T(0.5 * K_[i]) * theta[i] * theta[i] - m[i] * theta[i];
    return e;
  }

  template <typename T>
  void PullBackT(const T* q_P, const T*, const T*, const T* mu_C, T* g_omega_P, T* g_coords) const {
    for (int i = 0; i < 3; ++i) g_omega_P[i] = mu_C[i];
    QuatRotateInverse(q_P, mu_C, g_coords);
  }

  template <typename T>
  T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad& load, T* g_omega_P,
                       T* g_coords) const {
    T theta[3], m[3], g_theta[3], theta_W[3];
    QuatLogUnwrapped(coords, theta);
    ParentMoment(q_P, load, m);
    T e = T(0);
    for (int i = 0; i < 3; ++i) {
      e += T(0.5 * K_[i]) * theta[i] * theta[i] - m[i] * theta[i];
      g_theta[i] = T(K_[i]) * theta[i] - m[i];
    }
    LeftJacobianInverseTranspose(theta, g_theta, g_coords);
    QuatRotate(q_P, theta, theta_W);
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    Cross(M, theta_W, g_omega_P);
    return e;
  }

  bool SquaresSupported(const TransmittedLoad& load, std::string* why) const override {
    if (load.M_W.squaredNorm() == 0 || K_.minCoeff() > 0) return true;
    if (why)
      *why =
          "a spherical joint with a free direction (some kappa = 0) that transmits an end moment "
          "has a potential unbounded below, not a sum of squares; use kappa > 0 or another solver";
    return false;
  }
  int NumSquares() const override { return 6; }
  double SquaresConstant(const TransmittedLoad& load) const override {
    if (load.M_W.squaredNorm() == 0) return 0;
    return -load.M_W.squaredNorm() / (2 * K_.minCoeff());
  }
  template <typename T>
  void SquaresT(const T* q_P, const T* coords, const TransmittedLoad& load, T* res) const {
    using std::sqrt;
    T theta[3], m[3];
    QuatLogUnwrapped(coords, theta);
    const bool moment = load.M_W.squaredNorm() > 0;
    if (!moment) {
      for (int i = 0; i < 3; ++i) {
        res[i] = T(std::sqrt(K_[i])) * theta[i];
        res[3 + i] = T(0);
      }
      return;
    }
    ParentMoment(q_P, load, m);
    const double k_min = K_.minCoeff();
    for (int i = 0; i < 3; ++i) {
      res[i] = T(std::sqrt(K_[i])) * (theta[i] - m[i] / T(K_[i]));
      res[3 + i] = m[i] * T(std::sqrt(std::max(0.0, 1 / k_min - 1 / K_[i])));
    }
  }

 private:
  // m = R_P^T M: the transmitted moment on the parent's end directors.
  template <typename T>
  static void ParentMoment(const T* q_P, const TransmittedLoad& load, T* m) {
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    QuatRotateInverse(q_P, M, m);
  }

  Vec3 K_;  // K_1, K_2, K_3 on the parent's end directors
  double q_PC_[4];
};

}  // namespace

JointType SphericalJointType() {
  return {"spherical",
          "ball joint: R_C = R_P exp(hat(theta)) R_PC, r_C = r_P, theta the rotation vector in "
          "the parent's end frame",
          {NumberListKey("kappa", 3, "a spring stiffness >= 0, or a list [K1, K2, K3] of them",
                         "Q = 1/2 sum K_i theta_i^2 on the parent's end directors, F L / rad "
                         "(one number: isotropic; 0: free)")
               .AtLeast(0)
               .OrOne()},
          "ball",
          nullptr,
          [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
            const auto& K = s.Numbers("kappa");
            return std::make_unique<SphericalJoint>(Vec3(K[0], K[1], K[2]), Quat(f.R_PC));
          }};
}

}  // namespace jb
