// SPDX-License-Identifier: MIT
// The two building blocks of the joints: the pivot part (13)-(15), (25) and the slide part
// (30)-(34). Pivot, prismatic and cylindrical joints are compositions of these.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "models/joints/joint_model.h"
#include "models/joints/joint_spec.h"
#include "models/model_breaks.h"
#include "models/rotation.h"

namespace jb {

// Pivot part: the child frame turns by phi about director `axis` of the parent's end frame,
// R_C = R_P Rot(e_axis, phi) R_PC, so d^2_axis(0) = d^1_axis(l_1), (13).
//
// Report, (14)-(15) and (25): Q = kappa A_2 . B_2 with A_2, B_2 unit vectors in the plane
// normal to the shared director. Q is smallest where A_2 = -B_2, so theta_1, theta_2 must be
// chosen so that A_2 = -B_2 in the reference configuration (the report only asks that the
// moment (14) vanish there, which A_2 = +B_2 satisfies too, at a maximum of Q: an unstable
// reference). With that choice Q + kappa = kappa (1 - cos phi), the cosine law used here; the
// moment about the axis is -dQ/dphi = -kappa sin phi, i.e. (14). The linear law kappa phi^2/2
// is a torsional spring, equal to the cosine law to O(phi^4).
struct PivotPart {
  int axis = 2;
  PivotLaw law = PivotLaw::kCosine;
  double kappa = 0;

  template <typename T>
  T Spring(const T& phi) const {
    using std::cos;
    return law == PivotLaw::kCosine ? T(kappa) * (T(1) - cos(phi)) : T(0.5 * kappa) * phi * phi;
  }
  template <typename T>
  T SpringDerivative(const T& phi) const {
    using std::sin;
    const T d = law == PivotLaw::kCosine ? T(kappa) * sin(phi) : T(kappa) * phi;
    // Tests' breaks (model_breaks.h).
    return (g_model_breaks.pivot_torque_sign ? -d : d) + T(g_model_breaks.pivot_torque_bias);
  }
  // Spatial direction of the shared director, R_P e_axis.
  template <typename T>
  void AxisW(const T* q_P, T* a_W) const {
    T e[3] = {T(0), T(0), T(0)};
    e[axis] = T(1);
    QuatRotate(q_P, e, a_W);
  }
  bool SquaresSupported(const Vec3& M_W, std::string* why) const {
    if (law == PivotLaw::kCosine && M_W.squaredNorm() > 0) {
      if (why)
        *why =
            "a cosine-law pivot that transmits an end moment has the potential "
            "kappa (1 - cos phi) - M phi, unbounded below and not a sum of squares; use the "
            "linear law or another solver";
      return false;
    }
    return true;
  }
  static constexpr int kNumSquares = 4;
  double SquaresConstant(const Vec3& M_W) const {
    return law == PivotLaw::kCosine ? 0.0 : -0.5 * M_W.squaredNorm() / kappa;
  }
  // cosine: kappa (1 - cos phi) = 1/2 (2 sqrt(kappa) sin(phi/2))^2;
  // linear: kappa phi^2/2 - phi M.a = 1/2 kappa (phi - M.a/kappa)^2 + |M x a|^2/(2 kappa)
  //         - |M|^2/(2 kappa), a = R_P e_axis unit.
  template <typename T>
  void Squares(const T* q_P, const T& phi, const Vec3& M_W, T* res) const {
    using std::sin;
    const double sk = std::sqrt(kappa);
    if (law == PivotLaw::kCosine) {
      res[0] = T(2 * sk) * sin(phi / T(2));
      res[1] = res[2] = res[3] = T(0);
      return;
    }
    T a[3];
    AxisW(q_P, a);
    const T M[3] = {T(M_W[0]), T(M_W[1]), T(M_W[2])};
    res[0] = T(sk) * (phi - Dot3(M, a) / T(kappa));
    T Mxa[3];
    Cross(M, a, Mxa);
    for (int i = 0; i < 3; ++i) res[1 + i] = Mxa[i] / T(sk);
  }
};

// Slide part: r_C = r_P + delta c, |delta| <= B (33). With the report's space-fixed axis c_1,
// Delta = r^1(l_1) - r^2(0) = -delta c_1 and Q = hat kappa/2 |Delta|^2 = hat kappa delta^2/2,
// (31) and (34). With a convected axis, c = R_P c_mat turns with the parent's end frame
// (the report calls the fixed axis "a first approximation", §5.1).
struct SlidePart {
  Vec3 c_W = Vec3::UnitX();    // space-fixed axis, unit
  Vec3 c_mat = Vec3::UnitX();  // the same axis in the parent's end frame (convected)
  bool convected = false;
  double kappa = 0;
  double bound = std::numeric_limits<double>::infinity();

  template <typename T>
  void AxisW(const T* q_P, T* c) const {
    if (convected) {
      const T cm[3] = {T(c_mat[0]), T(c_mat[1]), T(c_mat[2])};
      QuatRotate(q_P, cm, c);
    } else {
      for (int i = 0; i < 3; ++i) c[i] = T(c_W[i]);
    }
  }
  template <typename T>
  T Spring(const T& delta) const {
    return T(0.5 * kappa) * delta * delta;
  }
  static constexpr int kNumSquares = 4;
  double SquaresConstant(const Vec3& n_W) const {
    return convected ? -0.5 * n_W.squaredNorm() / kappa : -0.5 * std::pow(n_W.dot(c_W), 2) / kappa;
  }
  // kappa delta^2/2 - (n.c) delta = kappa/2 (delta - n.c/kappa)^2 - (n.c)^2/(2 kappa); for a
  // convected axis -(n.c)^2/(2 kappa) = |n x c|^2/(2 kappa) - |n|^2/(2 kappa), docs/design.md
  template <typename T>
  void Squares(const T* q_P, const T& delta, const Vec3& n_W, T* res) const {
    const double sk = std::sqrt(kappa);
    T c[3];
    AxisW(q_P, c);
    const T n[3] = {T(n_W[0]), T(n_W[1]), T(n_W[2])};
    res[0] = T(sk) * (delta - Dot3(n, c) / T(kappa));
    T nxc[3];
    Cross(n, c, nxc);
    for (int i = 0; i < 3; ++i) res[1 + i] = convected ? nxc[i] / T(sk) : T(0);
  }
};

}  // namespace jb
