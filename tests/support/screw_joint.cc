// SPDX-License-Identifier: MIT
// A joint type registered by the test binary, outside models/ (tests/support/screw_joint.h):
// a screw (helical) joint. The child turns by phi about a director a = R_P e_axis shared with
// the parent's end frame and advances along it by pitch * phi:
//   ChildFrame:  R_C = R_P Rot(e_axis, phi) R_PC,  r_C = r_P + p phi a;
//   Potential:   kappa phi^2 / 2 - phi c.a,  c = p n_W + M_W  (the work of n_W through
//                r_C - r_P = p phi a and of M_W through theta_W = phi a);
//   tangent map: omega_C = omega_P + a dphi,  dr_C = dr_P + p (a dphi + phi omega_P x a), so
//   PullBack:    g_omega_P = mu_C + p phi a x f_C,  g_phi = a.mu_C + p a.f_C;
//   gradient:    d/dphi = kappa phi - c.a,  d/domega_P = -phi a x c  (da = omega_P x a);
//   squares:     kappa phi^2/2 - phi c.a = 1/2 kappa (phi - c.a/kappa)^2 + |c x a|^2/(2 kappa)
//                - |c|^2/(2 kappa),  a unit.
// Only the JointModel interface and RegisterJointType are used, as a researcher's joint would.
#include "tests/support/screw_joint.h"

#include <cmath>
#include <limits>
#include <memory>

#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/rotation.h"

namespace jb::testing {
namespace {

class ScrewJoint : public JointModelT<ScrewJoint> {
 public:
  ScrewJoint(int axis, double kappa, double pitch, const Quat& q_PC)
      : axis_(axis), kappa_(kappa), pitch_(pitch), q_PC_{q_PC.w(), q_PC.x(), q_PC.y(), q_PC.z()} {}

  int NumCoordinates() const override { return 1; }
  CoordinateKind Kind(int) const override { return CoordinateKind::kAngle; }
  std::string CoordinateName(int) const override { return "angle"; }
  double LowerBound(int) const override { return -std::numeric_limits<double>::infinity(); }
  double UpperBound(int) const override { return std::numeric_limits<double>::infinity(); }

  template <typename T>
  void Axis(const T* q_P, T* a) const {
    T e[3] = {T(0), T(0), T(0)};
    e[axis_] = T(1);
    QuatRotate(q_P, e, a);
  }
  template <typename T>
  void Work(const TransmittedLoad& load, T* c) const {
    for (int i = 0; i < 3; ++i) c[i] = T(pitch_ * load.n_W[i] + load.M_W[i]);
  }

  template <typename T>
  void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C) const {
    const T q_PC[4] = {T(q_PC_[0]), T(q_PC_[1]), T(q_PC_[2]), T(q_PC_[3])};
    T q_rot[4], q_tmp[4], a[3];
    QuatAboutAxis(axis_, coords[0], q_rot);
    QuatMul(q_P, q_rot, q_tmp);
    QuatMul(q_tmp, q_PC, q_C);
    Axis(q_P, a);
    for (int i = 0; i < 3; ++i) r_C[i] = r_P[i] + T(pitch_) * coords[0] * a[i];
  }

  template <typename T>
  T PotentialT(const T* q_P, const T* coords, const TransmittedLoad& load) const {
    T a[3], c[3];
    Axis(q_P, a);
    Work(load, c);
    return T(0.5 * kappa_) * coords[0] * coords[0] - coords[0] * Dot3(c, a);
  }

  template <typename T>
  void PullBackT(const T* q_P, const T* coords, const T* f_C, const T* mu_C, T* g_omega_P,
                 T* g_coords) const {
    T a[3], axf[3];
    Axis(q_P, a);
    Cross(a, f_C, axf);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = mu_C[i] + T(pitch_) * coords[0] * axf[i];
    g_coords[0] = Dot3(a, mu_C) + T(pitch_) * Dot3(a, f_C);
  }

  template <typename T>
  T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad& load, T* g_omega_P,
                       T* g_coords) const {
    T a[3], c[3], axc[3];
    Axis(q_P, a);
    Work(load, c);
    Cross(a, c, axc);
    g_coords[0] = T(kappa_) * coords[0] - Dot3(c, a);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = -coords[0] * axc[i];
    return T(0.5 * kappa_) * coords[0] * coords[0] - coords[0] * Dot3(c, a);
  }

  bool SquaresSupported(const TransmittedLoad&, std::string*) const override { return true; }
  int NumSquares() const override { return 4; }
  double SquaresConstant(const TransmittedLoad& load) const override {
    return -0.5 * (pitch_ * load.n_W + load.M_W).squaredNorm() / kappa_;
  }
  template <typename T>
  void SquaresT(const T* q_P, const T* coords, const TransmittedLoad& load, T* res) const {
    T a[3], c[3], cxa[3];
    Axis(q_P, a);
    Work(load, c);
    Cross(c, a, cxa);
    const double sk = std::sqrt(kappa_);
    res[0] = T(sk) * (coords[0] - Dot3(c, a) / T(kappa_));
    for (int i = 0; i < 3; ++i) res[1 + i] = cxa[i] / T(sk);
  }

  std::vector<Vec3> DrawAxes(const double* q_P, const double*) const override {
    double a[3];
    Axis(q_P, a);
    return {Vec3(a[0], a[1], a[2])};
  }

 private:
  int axis_;
  double kappa_, pitch_;
  double q_PC_[4];
};

JointType ScrewType() {
  return {
      kScrewJointType,
      "a screw joint (tests): turn phi about a shared director and advance pitch * phi",
      {DirectorKey("axis", "the shared director i_1 = i_2"),
       NumberKey("kappa", "a stiffness kappa > 0", "the spring kappa phi^2/2, F L / rad").Above(0),
       NumberKey("pitch", "a pitch", "the advance per radian, L / rad").Default(0.05)},
      "pivot",
      [](const JointSpec& s, const JointChain& c) { return CheckKeptDirector(s, "axis", c); },
      [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
        return std::make_unique<ScrewJoint>(s.Director("axis"), s.Number("kappa"),
                                            s.Number("pitch"), Quat(f.R_PC));
      }};
}

}  // namespace

void RegisterScrewJoint() {
  if (!FindJointType(kScrewJointType)) RegisterJointType(ScrewType());
}

}  // namespace jb::testing
