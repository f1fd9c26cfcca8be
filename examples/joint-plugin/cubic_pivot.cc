// SPDX-License-Identifier: MIT
// An out-of-tree joint type, `cubic-pivot`: a pivot (the child turns by phi about a director
// shared with the parent's end frame, as the built-in `pivot`) whose spring is nonlinear,
//   moment k1 phi + k3 phi^3,   energy Q(phi) = k1 phi^2 / 2 + k3 phi^4 / 4,
// scene `{type: cubic-pivot, axis: i, k1: K1, k3: K3}` with k1 > 0, k3 >= 0. Built into
// libjointbench_cubic_pivot.so by this folder's CMakeLists.txt and loaded with `--plugin` or a
// scene's `plugins:` (README.md, docs/plugins.md).
//
// The model (models/joints/joint_model.h's contract), with a = R_P e_axis the shared director
// in world components and M the transmitted conservative moment:
//   ChildFrame:  R_C = R_P Rot(e_axis, phi) R_PC,  r_C = r_P;
//   Potential:   Q(phi) - phi M.a;
//   tangent map: omega_C = omega_P + a dphi, dr_C = dr_P, hence
//   PullBack:    g_omega_P = mu_C, g_phi = a.mu_C;
//   gradient:    d/dphi = k1 phi + k3 phi^3 - M.a,  d/domega_P = -phi a x M  (da = omega_P x a).
// Squares (the ceres-energy solver): without a transmitted moment,
//   Q = 1/2 ((sqrt(k1) phi)^2 + (sqrt(k3/2) phi^2)^2),
// two residuals and constant 0. With a moment, Q - phi M.a is bounded below (k3 > 0) but has no
// such form in closed form here: unsupported, with the reason (use newton-rtr, the default, or
// ceres-equilibrium).
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/plugin.h"
#include "models/rotation.h"

namespace {

using jb::JetD;
using jb::TransmittedLoad;

class CubicPivot : public jb::JointModelT<CubicPivot> {
 public:
  CubicPivot(int axis, double k1, double k3, const jb::Quat& q_PC) : axis_(axis), k1_(k1), k3_(k3) {
    q_PC_[0] = q_PC.w();
    q_PC_[1] = q_PC.x();
    q_PC_[2] = q_PC.y();
    q_PC_[3] = q_PC.z();
  }

  int NumCoordinates() const override { return 1; }
  jb::CoordinateKind Kind(int) const override { return jb::CoordinateKind::kAngle; }
  std::string CoordinateName(int) const override { return "angle"; }
  double LowerBound(int) const override { return -std::numeric_limits<double>::infinity(); }
  double UpperBound(int) const override { return std::numeric_limits<double>::infinity(); }

  template <typename T>
  T Spring(const T& phi) const {
    const T phi2 = phi * phi;
    return T(0.5 * k1_) * phi2 + T(0.25 * k3_) * phi2 * phi2;
  }
  template <typename T>
  T SpringMoment(const T& phi) const {
    return T(k1_) * phi + T(k3_) * phi * phi * phi;
  }
  // a = R_P e_axis.
  template <typename T>
  void Axis(const T* q_P, T* a) const {
    T e[3] = {T(0), T(0), T(0)};
    e[axis_] = T(1);
    jb::QuatRotate(q_P, e, a);
  }

  template <typename T>
  void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C) const {
    const T q_PC[4] = {T(q_PC_[0]), T(q_PC_[1]), T(q_PC_[2]), T(q_PC_[3])};
    T q_rot[4], q_tmp[4];
    jb::QuatAboutAxis(axis_, coords[0], q_rot);
    jb::QuatMul(q_P, q_rot, q_tmp);
    jb::QuatMul(q_tmp, q_PC, q_C);
    for (int i = 0; i < 3; ++i) r_C[i] = r_P[i];
  }

  template <typename T>
  T PotentialT(const T* q_P, const T* coords, const TransmittedLoad& load) const {
    T a[3];
    Axis(q_P, a);
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    return Spring(coords[0]) - coords[0] * jb::Dot3(M, a);
  }

  template <typename T>
  void PullBackT(const T* q_P, const T* coords, const T* f_C, const T* mu_C, T* g_omega_P,
                 T* g_coords) const {
    T a[3];
    Axis(q_P, a);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = mu_C[i];
    g_coords[0] = jb::Dot3(a, mu_C);
  }

  template <typename T>
  T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad& load, T* g_omega_P,
                       T* g_coords) const {
    T a[3], axM[3];
    Axis(q_P, a);
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    jb::Cross(a, M, axM);
    g_coords[0] = SpringMoment(coords[0]) - jb::Dot3(M, a);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = -coords[0] * axM[i];
    return Spring(coords[0]) - coords[0] * jb::Dot3(M, a);
  }

  bool SquaresSupported(const TransmittedLoad& load, std::string* why) const override {
    if (load.M_W.squaredNorm() == 0) return true;
    if (why)
      *why =
          "a cubic-pivot that transmits an end moment has the potential k1 phi^2/2 + k3 phi^4/4 - "
          "phi M.a, for which no sum-of-squares form is implemented; use newton-rtr or "
          "ceres-equilibrium";
    return false;
  }
  int NumSquares() const override { return 2; }
  double SquaresConstant(const TransmittedLoad&) const override { return 0; }
  template <typename T>
  void SquaresT(const T*, const T* coords, const TransmittedLoad&, T* res) const {
    res[0] = T(std::sqrt(k1_)) * coords[0];
    res[1] = T(std::sqrt(0.5 * k3_)) * coords[0] * coords[0];
  }

  std::vector<jb::Vec3> DrawAxes(const double* q_P, const double*) const override {
    double a[3];
    Axis(q_P, a);
    return {jb::Vec3(a[0], a[1], a[2])};
  }

 private:
  int axis_;  // 0, 1, 2: the shared director
  double k1_, k3_;
  double q_PC_[4];
};

jb::JointType CubicPivotType() {
  return {"cubic-pivot",
          "a pivot with the nonlinear spring moment k1 phi + k3 phi^3 (plug-in example)",
          {jb::DirectorKey("axis", "the shared director i_1 = i_2 of (13)"),
           jb::NumberKey("k1", "a linear stiffness k1 > 0", "k1 of k1 phi + k3 phi^3, F L / rad")
               .Above(0),
           jb::NumberKey("k3", "a cubic stiffness k3 >= 0", "k3 of k1 phi + k3 phi^3, F L / rad^3")
               .AtLeast(0)
               .Default(0.0)},
          "pivot",
          // The child's `rotation` must keep the shared director, as for the built-in pivot.
          [](const jb::JointSpec& s, const jb::JointChain& c) {
            return jb::CheckKeptDirector(s, "axis", c);
          },
          [](const jb::JointSpec& s, const jb::JointFrames& f) -> std::unique_ptr<jb::JointModel> {
            return std::make_unique<CubicPivot>(s.Director("axis"), s.Number("k1"), s.Number("k3"),
                                                jb::Quat(f.R_PC));
          }};
}

void Register() { jb::RegisterJointType(CubicPivotType()); }

}  // namespace

JB_PLUGIN("cubic-pivot", Register)
