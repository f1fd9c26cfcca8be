// SPDX-License-Identifier: MIT
// The four joints of the report as compositions of a pivot part and a slide part
// (a cylindrical joint "is the combination of a pivot and a prismatic joint", §5.2):
//   rigid       = neither        R_C = R_P R_PC,                    r_C = r_P
//   pivot       = angle          R_C = R_P Rot(e_a, phi) R_PC,      r_C = r_P          (13)
//   prismatic   = slide          R_C = R_P R_PC,                    r_C = r_P + delta c (30)
//   cylindrical = angle + slide  both                                                  (36)
// Coordinates: the angle first (if any), then the slide. One template rather than four copies
// of the same frame algebra; a joint of another kind derives from JointModelT directly.
#pragma once

#include <limits>

#include "models/joints/joint_parts.h"

namespace jb {

template <bool kAngle, bool kSlide>
class ComposedJoint : public JointModelT<ComposedJoint<kAngle, kSlide>> {
 public:
  ComposedJoint(const PivotPart& pivot, const SlidePart& slide, const Quat& q_PC)
      : pivot_(pivot), slide_(slide) {
    q_PC_[0] = q_PC.w();
    q_PC_[1] = q_PC.x();
    q_PC_[2] = q_PC.y();
    q_PC_[3] = q_PC.z();
  }

  int NumCoordinates() const override { return int(kAngle) + int(kSlide); }
  CoordinateKind Kind(int i) const override {
    return (kAngle && i == 0) ? CoordinateKind::kAngle : CoordinateKind::kSlide;
  }
  std::string CoordinateName(int i) const override {
    return Kind(i) == CoordinateKind::kAngle ? "angle" : "slide";
  }
  double LowerBound(int i) const override {
    return Kind(i) == CoordinateKind::kSlide ? -slide_.bound
                                             : -std::numeric_limits<double>::infinity();
  }
  double UpperBound(int i) const override {
    return Kind(i) == CoordinateKind::kSlide ? slide_.bound
                                             : std::numeric_limits<double>::infinity();
  }

  template <typename T>
  void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C) const {
    const T q_PC[4] = {T(q_PC_[0]), T(q_PC_[1]), T(q_PC_[2]), T(q_PC_[3])};
    if constexpr (kAngle) {
      T q_rot[4], q_tmp[4];
      QuatAboutAxis(pivot_.axis, coords[0], q_rot);
      QuatMul(q_P, q_rot, q_tmp);
      QuatMul(q_tmp, q_PC, q_C);
    } else {
      QuatMul(q_P, q_PC, q_C);
    }
    for (int i = 0; i < 3; ++i) r_C[i] = r_P[i];
    if constexpr (kSlide) {
      T c[3];
      slide_.AxisW(q_P, c);
      const T& delta = coords[int(kAngle)];
      for (int i = 0; i < 3; ++i) r_C[i] += delta * c[i];
    }
  }

  template <typename T>
  T PotentialT(const T* q_P, const T* coords, const TransmittedLoad& load) const {
    T e = T(0);
    if constexpr (kAngle) {
      T a[3];
      pivot_.AxisW(q_P, a);
      const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
      e += pivot_.Spring(coords[0]) - coords[0] * Dot3(M, a);
    }
    if constexpr (kSlide) {
      T c[3];
      slide_.AxisW(q_P, c);
      const T n[3] = {T(load.n_W[0]), T(load.n_W[1]), T(load.n_W[2])};
      const T& delta = coords[int(kAngle)];
      e += slide_.Spring(delta) - delta * Dot3(n, c);
    }
    return e;
  }

  // Tangent map of ChildFrameT: omega_C = omega_P + a_W dphi (the turn about the shared
  // director a_W = R_P e_axis, (13)); dr_C = dr_P + c_W ddelta [+ delta omega_P x c_W when the
  // axis is convected]. PullBackT is its transpose.
  template <typename T>
  void PullBackT(const T* q_P, const T* coords, const T* f_C, const T* mu_C, T* g_omega_P,
                 T* g_coords) const {
    for (int i = 0; i < 3; ++i) g_omega_P[i] = mu_C[i];
    if constexpr (kAngle) {
      T a[3];
      pivot_.AxisW(q_P, a);
      g_coords[0] = Dot3(a, mu_C);
    }
    if constexpr (kSlide) {
      T c[3];
      slide_.AxisW(q_P, c);
      g_coords[int(kAngle)] = Dot3(c, f_C);
      if (slide_.convected) {
        T cxf[3];
        Cross(c, f_C, cxf);
        for (int i = 0; i < 3; ++i) g_omega_P[i] += coords[int(kAngle)] * cxf[i];
      }
    }
  }

  // PotentialT and its gradient: d/dphi = Q'(phi) - M.a_W, d/ddelta = kappa_hat delta - n.c_W,
  // d/domega_P = -phi a_W x M [- delta c_W x n, convected axis] (d a_W = omega_P x a_W).
  template <typename T>
  T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad& load, T* g_omega_P,
                       T* g_coords) const {
    for (int i = 0; i < 3; ++i) g_omega_P[i] = T(0);
    if constexpr (kAngle) {
      T a[3], axM[3];
      pivot_.AxisW(q_P, a);
      const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
      Cross(a, M, axM);
      g_coords[0] = pivot_.SpringDerivative(coords[0]) - Dot3(M, a);
      for (int i = 0; i < 3; ++i) g_omega_P[i] -= coords[0] * axM[i];
    }
    if constexpr (kSlide) {
      T c[3], cxn[3];
      slide_.AxisW(q_P, c);
      const T n[3] = {T(load.n_W[0]), T(load.n_W[1]), T(load.n_W[2])};
      const T& delta = coords[int(kAngle)];
      g_coords[int(kAngle)] = T(slide_.kappa) * delta - Dot3(n, c);
      if (slide_.convected) {
        Cross(c, n, cxn);
        for (int i = 0; i < 3; ++i) g_omega_P[i] -= delta * cxn[i];
      }
    }
    return PotentialT(q_P, coords, load);
  }

  bool SquaresSupported(const TransmittedLoad& load, std::string* why) const override {
    if constexpr (kAngle) return pivot_.SquaresSupported(load.M_W, why);
    return true;
  }
  int NumSquares() const override {
    return (kAngle ? PivotPart::kNumSquares : 0) + (kSlide ? SlidePart::kNumSquares : 0);
  }
  double SquaresConstant(const TransmittedLoad& load) const override {
    double c = 0;
    if constexpr (kAngle) c += pivot_.SquaresConstant(load.M_W);
    if constexpr (kSlide) c += slide_.SquaresConstant(load.n_W);
    return c;
  }
  template <typename T>
  void SquaresT(const T* q_P, const T* coords, const TransmittedLoad& load, T* res) const {
    if constexpr (kAngle) pivot_.Squares(q_P, coords[0], load.M_W, res);
    if constexpr (kSlide)
      slide_.Squares(q_P, coords[int(kAngle)], load.n_W,
                     res + (kAngle ? PivotPart::kNumSquares : 0));
  }

  // The shared director R_P e_axis, then the slide axis.
  std::vector<Vec3> DrawAxes(const double* q_P, const double* coords) const override {
    std::vector<Vec3> axes;
    double a[3];
    if constexpr (kAngle) {
      pivot_.AxisW(q_P, a);
      axes.emplace_back(a[0], a[1], a[2]);
    }
    if constexpr (kSlide) {
      slide_.AxisW(q_P, a);
      axes.emplace_back(a[0], a[1], a[2]);
    }
    return axes;
  }

 private:
  PivotPart pivot_;
  SlidePart slide_;
  double q_PC_[4];
};

}  // namespace jb
