// SPDX-License-Identifier: MIT
// The universal (Cardan, Hooke) joint, scene `{type: universal, axes: [i, j], kappa: [K1, K2],
// law: cosine|linear}`: the child turns by phi1 about director i of the parent's end frame,
// then by phi2 about director j of the frame so turned (the cross's second arm is carried by
// the first), positions continuous:
//   R_C = R_P Rot(e_i, phi1) Rot(e_j, phi2) R_PC,   r_C = r_P,   i != j,
// with spatial axes a1 = R_P e_i and a2 = R_P Rot(e_i, phi1) e_j (a2 is normal to a1). The
// child's `rotation` R_1 = R_PC^T only sets its reference frame: no director is kept.
//
// Springs: each angle its own, as the pivot's (models/joints/joint_parts.h):
// Q_k = K_k (1 - cos phi_k) (cosine) or K_k phi_k^2 / 2 (linear), K_k >= 0 (0: free). The work
// of a transmitted conservative moment M is M . theta with the accumulated rotation vector
// theta = phi1 a1 + phi2 a2 (in a plane normal to a1 or to a2 it is the turn, as for a pivot):
//   Potential = Q1(phi1) + Q2(phi2) - phi1 M.a1 - phi2 M.a2.
// Tangent map (spatial rotation vectors, q <- exp(omega) q):
//   omega_C = omega_P + a1 dphi1 + a2 dphi2,  dr_C = dr_P,
// since d/dphi1 turns about R_P Rot1 e_i = a1 and d/dphi2 about R_P Rot1 Rot2 e_j = a2. Hence
//   PullBack:  g_omega_P = mu_C, g_phi1 = a1 . mu_C, g_phi2 = a2 . mu_C;
//   gradient:  d/dphi1 = Q1' - M.a1 - phi2 M.(a1 x a2)   (da2/dphi1 = a1 x a2),
//              d/dphi2 = Q2' - M.a2,
//              d/domega_P = -phi1 a1 x M - phi2 a2 x M    (da = omega_P x a).
// Squares: each angle is a pivot part about its own axis (the second about director j of
// R_P Rot(e_i, phi1)), so the pivot's completion holds per angle with |a_k| = 1: cosine
// K (1 - cos phi) = 1/2 (2 sqrt(K) sin(phi/2))^2 without a moment; linear
// K phi^2/2 - phi M.a = 1/2 K (phi - M.a/K)^2 + |M x a|^2/(2K) - |M|^2/(2K). Not a sum of
// squares (unbounded below) when a moment is transmitted through a cosine or a free (K = 0) angle.
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "models/joints/joint_parts.h"
#include "models/joints/joint_type.h"

namespace jb {
namespace {

class UniversalJoint : public JointModelT<UniversalJoint> {
 public:
  UniversalJoint(const PivotPart& first, const PivotPart& second, const Quat& q_PC)
      : first_(first), second_(second) {
    q_PC_[0] = q_PC.w();
    q_PC_[1] = q_PC.x();
    q_PC_[2] = q_PC.y();
    q_PC_[3] = q_PC.z();
  }

  int NumCoordinates() const override { return 2; }
  CoordinateKind Kind(int) const override { return CoordinateKind::kAngle; }
  std::string CoordinateName(int i) const override { return i == 0 ? "angle1" : "angle2"; }
  double LowerBound(int) const override { return -std::numeric_limits<double>::infinity(); }
  double UpperBound(int) const override { return std::numeric_limits<double>::infinity(); }

  // The frame R_P Rot(e_i, phi1) that carries the second axis.
  template <typename T>
  void TurnedFrame(const T* q_P, const T& phi1, T* q_P1) const {
    T q1[4];
    QuatAboutAxis(first_.axis, phi1, q1);
    QuatMul(q_P, q1, q_P1);
  }
  template <typename T>
  void Axes(const T* q_P, const T& phi1, T* a1, T* a2) const {
    T q_P1[4];
    TurnedFrame(q_P, phi1, q_P1);
    first_.AxisW(q_P, a1);
    second_.AxisW(q_P1, a2);
  }

  template <typename T>
  void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C) const {
    const T q_PC[4] = {T(q_PC_[0]), T(q_PC_[1]), T(q_PC_[2]), T(q_PC_[3])};
    T q_P1[4], q2[4], q_P12[4];
    TurnedFrame(q_P, coords[0], q_P1);
    QuatAboutAxis(second_.axis, coords[1], q2);
    QuatMul(q_P1, q2, q_P12);
    QuatMul(q_P12, q_PC, q_C);
    for (int i = 0; i < 3; ++i) r_C[i] = r_P[i];
  }

  template <typename T>
  T PotentialT(const T* q_P, const T* coords, const TransmittedLoad& load) const {
    T a1[3], a2[3];
    Axes(q_P, coords[0], a1, a2);
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    return first_.Spring(coords[0]) + second_.Spring(coords[1]) - coords[0] * Dot3(M, a1) -
           coords[1] * Dot3(M, a2);
  }

  template <typename T>
  void PullBackT(const T* q_P, const T* coords, const T* f_C, const T* mu_C, T* g_omega_P,
                 T* g_coords) const {
    T a1[3], a2[3];
    Axes(q_P, coords[0], a1, a2);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = mu_C[i];
    g_coords[0] = Dot3(a1, mu_C);
    g_coords[1] = Dot3(a2, mu_C);
  }

  template <typename T>
  T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad& load, T* g_omega_P,
                       T* g_coords) const {
    T a1[3], a2[3], a1xa2[3], a1xM[3], a2xM[3];
    Axes(q_P, coords[0], a1, a2);
    const T M[3] = {T(load.M_W[0]), T(load.M_W[1]), T(load.M_W[2])};
    Cross(a1, a2, a1xa2);
    Cross(a1, M, a1xM);
    Cross(a2, M, a2xM);
    g_coords[0] = first_.SpringDerivative(coords[0]) - Dot3(M, a1) - coords[1] * Dot3(M, a1xa2);
    g_coords[1] = second_.SpringDerivative(coords[1]) - Dot3(M, a2);
    for (int i = 0; i < 3; ++i) g_omega_P[i] = -coords[0] * a1xM[i] - coords[1] * a2xM[i];
    return first_.Spring(coords[0]) + second_.Spring(coords[1]) - coords[0] * Dot3(M, a1) -
           coords[1] * Dot3(M, a2);
  }

  bool SquaresSupported(const TransmittedLoad& load, std::string* why) const override {
    if (load.M_W.squaredNorm() == 0) return true;
    for (const PivotPart* p : {&first_, &second_}) {
      if (p->law == PivotLaw::kCosine || p->kappa == 0) {
        if (why)
          *why = std::string("a universal joint that transmits an end moment through a ") +
                 (p->kappa == 0 ? "free (kappa = 0)" : "cosine-law") +
                 " angle has a potential unbounded below, not a sum of squares; use the linear "
                 "law with kappa > 0 or another solver";
        return false;
      }
    }
    return true;
  }
  int NumSquares() const override { return 2 * PivotPart::kNumSquares; }
  double SquaresConstant(const TransmittedLoad& load) const override {
    if (load.M_W.squaredNorm() == 0) return 0;  // also for K = 0 (supported only then)
    return first_.SquaresConstant(load.M_W) + second_.SquaresConstant(load.M_W);
  }
  template <typename T>
  void SquaresT(const T* q_P, const T* coords, const TransmittedLoad& load, T* res) const {
    T q_P1[4];
    TurnedFrame(q_P, coords[0], q_P1);
    AngleSquares(first_, q_P, coords[0], load.M_W, res);
    AngleSquares(second_, q_P1, coords[1], load.M_W, res + PivotPart::kNumSquares);
  }

  std::vector<Vec3> DrawAxes(const double* q_P, const double* coords) const override {
    double a1[3], a2[3];
    Axes(q_P, coords[0], a1, a2);
    return {Vec3(a1[0], a1[1], a1[2]), Vec3(a2[0], a2[1], a2[2])};
  }

 private:
  // One angle's squares; a free angle (K = 0, supported without a moment only) has none.
  template <typename T>
  static void AngleSquares(const PivotPart& p, const T* q, const T& phi, const Vec3& M_W, T* res) {
    if (p.kappa == 0) {
      for (int i = 0; i < PivotPart::kNumSquares; ++i) res[i] = T(0);
      return;
    }
    p.Squares(q, phi, M_W, res);
  }

  PivotPart first_, second_;  // axes i and j, each with its angle's law and stiffness
  double q_PC_[4];
};

}  // namespace

JointType UniversalJointType() {
  return {"universal",
          "Cardan joint: R_C = R_P Rot(e_i, phi1) Rot(e_j, phi2) R_PC, r_C = r_P, the second "
          "axis turned by the first",
          {DirectorPairKey("axes",
                           "[i, j]: directors of the parent's end frame; j turns with "
                           "phi1 (i != j)"),
           NumberListKey("kappa", 2, "a pair [K1, K2] of spring stiffnesses >= 0",
                         "the springs of phi1 and phi2, F L / rad (0: free)")
               .AtLeast(0),
           ChoicesKey("law", {"cosine", "linear"}, 2,
                      "each angle's spring K (1 - cos phi) or K phi^2 / 2; one word or a pair")},
          "cross",
          nullptr,
          [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
            const auto ij = s.Directors("axes");
            const auto& K = s.Numbers("kappa");
            const auto& law = s.Words("law");
            return std::make_unique<UniversalJoint>(
                PivotPart{ij[0], PivotLawFromName(law[0]), K[0]},
                PivotPart{ij[1], PivotLawFromName(law[1]), K[1]}, Quat(f.R_PC));
          }};
}

}  // namespace jb
