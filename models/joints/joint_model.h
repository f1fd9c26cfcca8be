// SPDX-License-Identifier: MIT
// JointModel: the extension point for a joint between beam k (parent) and beam k+1 (child),
// in reduced coordinates (docs/design.md): the constraints of the report's manifold K hold by
// construction, never by penalty.
//
// Contract of an implementation:
//   * NumCoordinates(): the number of coordinate blocks; each block's kind, name and box bounds
//     (slides: -B <= delta <= B; bounds apply to the scalar kinds only). These declare the
//     joint's unknowns: Problem builds its coordinate blocks from them alone
//     (models/problem.cc), and outputs name its state after them (State). A block is
//       angle, slide: one scalar (ambient 1, tangent 1), additive;
//       rotation:     a unit quaternion q_J = (w, x, y, z) of a rotation relative to the parent's
//                     end frame (ambient 4, tangent 3): q_J <- exp(omega) q_J with omega in the
//                     parent's end frame's components, the nodes' retraction (models/problem.h);
//                     its identity is the reference state.
//     The coordinates `coords` below are the blocks' ambient values one after the other (a
//     rotation's quaternion of unit norm); gradients g_coords are in tangent coordinates, block
//     after block. At most kMaxJointTangent tangent coordinates in all.
//   * ChildFrame: the child's start frame (r_C, q_C) from the parent's end frame (r_P, q_P) and
//     the coordinates; at coordinates 0 and the parent's reference frame it is the child's
//     reference frame.
//   * Potential: Q(coords) - n_W . (r_C - r_P) - M_W . theta_W, the spring energy minus the
//     work, through the joint's own motion, of the force n_W and conservative moment M_W that
//     the joint transmits (the loads applied downstream). theta_W is the spatial rotation
//     vector of the joint's relative rotation, accumulated (not wrapped): phi R_P e_axis for a
//     pivot, phi1 a1 + phi2 a2 for a universal joint (models/joints/universal_joint.cc).
//   * PullBack: the transpose of ChildFrame's tangent map. Given the gradient (f_C, mu_C) of a
//     function of the child's start frame in its tangent coordinates (dr_C, omega_C of
//     models/problem.h), its gradient with respect to the parent's rotation omega_P and the
//     coordinates (with respect to r_P it is f_C).
//   * PotentialGradient: Potential and its gradient with respect to omega_P and the coordinates.
//     PullBack and PotentialGradient are analytic, so that one level of forward differentiation
//     gives the exact tangent stiffness (models/tangent_model.h).
//   * Squares / SquaresConstant: Potential = 1/2 |Squares|^2 + SquaresConstant, exactly, when
//     SquaresSupported(); used by the ceres-energy solver (docs/design.md).
//   * DrawAxes: the world axes a drawing of the joint shows at a state (optional).
// Implementations write each of these once, templated on the scalar (JointModelT below). A joint
// type is registered with its scene keys and the factory of its model in models/joints/registry.cc
// (models/joints/joint_type.h).
#pragma once

#include <ceres/jet.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "models/types.h"

namespace jb {

enum class CoordinateKind { kAngle, kSlide, kRotation };

// Ambient and tangent sizes of a coordinate block.
inline constexpr int AmbientSize(CoordinateKind k) {
  return k == CoordinateKind::kRotation ? 4 : 1;
}
inline constexpr int TangentSize(CoordinateKind k) {
  return k == CoordinateKind::kRotation ? 3 : 1;
}

// Bounds of a joint's coordinates: the term of a child's first element reads the parent's last
// node (6 tangent coordinates), the joint's and the child's first node (6) in one JetD.
inline constexpr int kMaxJointTangent = 4;
inline constexpr int kMaxJointAmbient = 8;

// One named scalar of a joint's state (the solve JSON's joints[k] keys, runs.csv, VTK, Python).
struct NamedValue {
  std::string name;
  double value = 0;
  bool length = false;  // a length (a slide, L), else an angle (rad)
};

// Stride of the dynamic automatic differentiation of the terms that involve joints.
inline constexpr int kJetStride = 16;
using JetD = ceres::Jet<double, kJetStride>;

// The transmitted load through a joint (sums of the loads applied downstream of it).
struct TransmittedLoad {
  Vec3 n_W = Vec3::Zero();  // force, F
  Vec3 M_W = Vec3::Zero();  // conservative moment, F L
};

class JointModel {
 public:
  virtual ~JointModel() = default;
  virtual int NumCoordinates() const = 0;
  virtual CoordinateKind Kind(int i) const = 0;
  // The coordinate's name in outputs ("angle", "slide", "rotation").
  virtual std::string CoordinateName(int i) const = 0;
  // Totals over the blocks.
  int AmbientSize() const;
  int TangentSize() const;
  // The state as named scalars, from the ambient coordinates: by default a scalar block is its
  // value under CoordinateName, a rotation block the rotation vector theta = log q_J in the
  // parent's end frame (|theta| < 2 pi, accumulated: q_J and -q_J differ by a turn) as
  // NAME_1, NAME_2, NAME_3.
  virtual std::vector<NamedValue> State(const double* coords) const;
  virtual double LowerBound(int i) const = 0;
  virtual double UpperBound(int i) const = 0;

  virtual void ChildFrame(const double* r_P, const double* q_P, const double* coords, double* r_C,
                          double* q_C) const = 0;
  virtual void ChildFrame(const JetD* r_P, const JetD* q_P, const JetD* coords, JetD* r_C,
                          JetD* q_C) const = 0;
  virtual double Potential(const double* q_P, const double* coords,
                           const TransmittedLoad& load) const = 0;
  virtual JetD Potential(const JetD* q_P, const JetD* coords,
                         const TransmittedLoad& load) const = 0;

  virtual void PullBack(const double* q_P, const double* coords, const double* f_C,
                        const double* mu_C, double* g_omega_P, double* g_coords) const = 0;
  virtual void PullBack(const JetD* q_P, const JetD* coords, const JetD* f_C, const JetD* mu_C,
                        JetD* g_omega_P, JetD* g_coords) const = 0;
  virtual double PotentialGradient(const double* q_P, const double* coords,
                                   const TransmittedLoad& load, double* g_omega_P,
                                   double* g_coords) const = 0;
  virtual JetD PotentialGradient(const JetD* q_P, const JetD* coords, const TransmittedLoad& load,
                                 JetD* g_omega_P, JetD* g_coords) const = 0;

  // Sum-of-squares form. `why` receives the reason when unsupported.
  virtual bool SquaresSupported(const TransmittedLoad& load, std::string* why) const = 0;
  virtual int NumSquares() const = 0;
  virtual double SquaresConstant(const TransmittedLoad& load) const = 0;
  virtual void Squares(const double* q_P, const double* coords, const TransmittedLoad& load,
                       double* res) const = 0;
  virtual void Squares(const JetD* q_P, const JetD* coords, const TransmittedLoad& load,
                       JetD* res) const = 0;

  // The joint's axes in world components at the parent's end frame q_P (w, x, y, z) and the
  // coordinates, for drawings (the solve JSON's joints[k].draw.axes): a pivot's shared
  // director, a slide's axis, a universal joint's two axes. None by default.
  virtual std::vector<Vec3> DrawAxes(const double* q_P, const double* coords) const { return {}; }
};

// Implements the virtual interface from templated members of Derived:
//   template <T> void ChildFrameT(const T* r_P, const T* q_P, const T* coords, T* r_C, T* q_C);
//   template <T> T PotentialT(const T* q_P, const T* coords, const TransmittedLoad&);
//   template <T> void SquaresT(const T* q_P, const T* coords, const TransmittedLoad&, T* res);
//   template <T> void PullBackT(const T* q_P, const T* coords, const T* f_C, const T* mu_C,
//                               T* g_omega_P, T* g_coords);
//   template <T> T PotentialGradientT(const T* q_P, const T* coords, const TransmittedLoad&,
//                                     T* g_omega_P, T* g_coords);
template <typename Derived>
class JointModelT : public JointModel {
 public:
  void ChildFrame(const double* r_P, const double* q_P, const double* c, double* r_C,
                  double* q_C) const override {
    self().ChildFrameT(r_P, q_P, c, r_C, q_C);
  }
  void ChildFrame(const JetD* r_P, const JetD* q_P, const JetD* c, JetD* r_C,
                  JetD* q_C) const override {
    self().ChildFrameT(r_P, q_P, c, r_C, q_C);
  }
  double Potential(const double* q_P, const double* c, const TransmittedLoad& l) const override {
    return self().PotentialT(q_P, c, l);
  }
  JetD Potential(const JetD* q_P, const JetD* c, const TransmittedLoad& l) const override {
    return self().PotentialT(q_P, c, l);
  }
  void PullBack(const double* q_P, const double* c, const double* f, const double* mu, double* g_w,
                double* g_c) const override {
    self().PullBackT(q_P, c, f, mu, g_w, g_c);
  }
  void PullBack(const JetD* q_P, const JetD* c, const JetD* f, const JetD* mu, JetD* g_w,
                JetD* g_c) const override {
    self().PullBackT(q_P, c, f, mu, g_w, g_c);
  }
  double PotentialGradient(const double* q_P, const double* c, const TransmittedLoad& l,
                           double* g_w, double* g_c) const override {
    return self().PotentialGradientT(q_P, c, l, g_w, g_c);
  }
  JetD PotentialGradient(const JetD* q_P, const JetD* c, const TransmittedLoad& l, JetD* g_w,
                         JetD* g_c) const override {
    return self().PotentialGradientT(q_P, c, l, g_w, g_c);
  }
  void Squares(const double* q_P, const double* c, const TransmittedLoad& l,
               double* res) const override {
    self().SquaresT(q_P, c, l, res);
  }
  void Squares(const JetD* q_P, const JetD* c, const TransmittedLoad& l, JetD* res) const override {
    self().SquaresT(q_P, c, l, res);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

// Coordinates moving along a tangent direction: out[i].a = coords[i] and out[i].v[0] the
// first-order change of the ambient coordinates along dxi (tangent coordinates, block after
// block): dxi on a scalar, [0, omega/2] q_J on a rotation (d/dt exp(t omega) q_J).
void SeedCoordinates(const JointModel& joint, const double* coords, const double* dxi, JetD* out);

// The ambient coordinates of `joint` from its blocks' values p[0], p[1], ... (one pointer per
// block, as a term's parameter blocks), rotation quaternions normalised.
template <typename T>
void GatherCoordinates(const JointModel& joint, T const* const* p, T* coords) {
  int a = 0;
  for (int i = 0; i < joint.NumCoordinates(); ++i) {
    const CoordinateKind k = joint.Kind(i);
    if (k == CoordinateKind::kRotation) {
      using std::sqrt;
      const T n =
          sqrt(p[i][0] * p[i][0] + p[i][1] * p[i][1] + p[i][2] * p[i][2] + p[i][3] * p[i][3]);
      for (int c = 0; c < 4; ++c) coords[a + c] = p[i][c] / n;
    } else {
      coords[a] = p[i][0];
    }
    a += AmbientSize(k);
  }
}

}  // namespace jb
