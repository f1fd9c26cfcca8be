// SPDX-License-Identifier: MIT
// The assembled problem of a scene: exactly the unknowns and energy terms that
// the scene needs, in reduced coordinates (docs/design.md). Immutable once assembled; solvers
// keep their scratch data elsewhere.
//
// Unknowns x (ambient coordinates), as parameter blocks:
//   per beam, nodes 1..N: position r_W (3) and unit quaternion q (4, w x y z) of R_WB;
//   per pivot support: the angle phi_0 (1); per joint: the coordinate blocks its JointModel
//   declares (NumCoordinates, Kind, bounds): angle and slide blocks (1), rotation blocks as
//   quaternion blocks (4, at the identity in the reference state; tangent omega in the
//   parent's end frame, q <- exp(omega) q as for the nodes).
// Node 0 of the first beam is the support's frame; node 0 of a later beam is the child frame of
// its joint. Tangent coordinates: dr (3), spatial rotation vector omega (3) with
// q <- exp(omega) q, and the scalars.
//
// Energy J_0 = J + Q - L of (29), with L measured from the reference configuration (L(ref) = 0,
// so J_0(ref) = 0; it differs from (26) by the constant work of the loads there).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/element.h"
#include "models/joints/joint_model.h"
#include "models/scene/scene.h"

namespace jb {

enum class BlockKind { kPosition, kQuaternion, kAngle, kSlide };

struct Block {
  BlockKind kind;
  int offset = 0;          // into x
  int size = 0;            // ambient size
  int tangent_offset = 0;  // into tangent vectors
  int tangent_size = 0;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct BeamLayout {
  int elements = 0;
  double h = 0;
  int first_block = -1;     // block of node 1's position; node n >= 1: r at first_block + 2(n-1)
  std::vector<Vec3> r_ref;  // reference frames of nodes 0..N
  std::vector<Quat> q_ref;
  int PositionBlock(int node) const { return first_block + 2 * (node - 1); }
  int QuaternionBlock(int node) const { return first_block + 2 * (node - 1) + 1; }
};

// Clamp (8), pivot support (9) or a joint to the ground at the first beam's start.
struct SupportModel {
  SupportType type = SupportType::kClamp;
  Quat q_ref = Quat::Identity();  // reference frame at s = 0
  int axis_index = 2;             // j_0 of (9): R_ref e_{j0} = sign u_0
  double sign = 1;
  Vec3 u0_W = Vec3::UnitZ();
  int block = -1;  // the angle's block, pivot support only
  // Joint support: the joint's model, parent frame (0, q_ref) fixed, R_PC = I, and the blocks
  // of its coordinates (in the model's order).
  std::shared_ptr<const JointModel> joint;
  std::vector<int> coord_blocks;
  // Frame of node 0: q = q_ref Rot(e_{j0}, sign phi_0) = Rot_W(u_0, phi_0) q_ref.
  template <typename T>
  void Frame(const T* phi, T* r, T* q) const;
  // Joint support: node 0 is the joint's child frame at coords (double or JetD).
  template <typename T>
  void JointFrame(const T* coords, T* r, T* q) const {
    const T r0[3] = {T(0), T(0), T(0)};
    const T q0[4] = {T(q_ref.w()), T(q_ref.x()), T(q_ref.y()), T(q_ref.z())};
    joint->ChildFrame(r0, q0, coords, r, q);
  }
  void ParentFrame(double* q) const {
    q[0] = q_ref.w(), q[1] = q_ref.x(), q[2] = q_ref.y(), q[3] = q_ref.z();
  }
};

struct JointLayout {
  int parent = 0;                 // beam index of the parent; the child is parent + 1
  std::vector<int> coord_blocks;  // the model's coordinates, in its order
  TransmittedLoad load;           // force and moment transmitted by the joint
};

enum class TermKind { kElement, kJoint, kSupport };

// One energy term and the blocks it reads, in the order its functor expects:
//   element, interior:      r_n, q_n, r_{n+1}, q_{n+1}
//   element 0, clamp:       r_1, q_1;   pivot support: phi_0, r_1, q_1;
//                           joint support: its coordinates, r_1, q_1
//   element 0 of beam b>0:  r_N, q_N (of beam b-1), joint coordinates, r_1, q_1
//   joint:                  q_N (of the parent), joint coordinates
//   support (pivot):        phi_0;   joint support: its coordinates
struct Term {
  TermKind kind = TermKind::kElement;
  int beam = 0, element = 0, joint = -1;
  std::vector<int> blocks;
  ElementData data;      // element terms
  TransmittedLoad load;  // support term: the moment transmitted by the support
};

// An element both of whose nodes are unknowns (not a beam's first): blocks r_n, q_n, r_{n+1},
// q_{n+1}.
inline bool IsInteriorElement(const Term& t) {
  return t.kind == TermKind::kElement && t.element > 0;
}

struct NodalForce {
  int beam, node;
  Vec3 F_W;
};
struct EndMoment {
  int beam;  // acts at the beam's last node
  Vec3 M_W;
};
// A conservative moment at a node (a tip moment at the last node, or a distributed moment's
// lumped share): potential -M_W . Theta_node.
struct NodalMoment {
  int beam, node;
  Vec3 M_W;
};

struct AssemblyOptions {
  int elements_override = 0;  // > 0: every beam gets this many elements
  double load_factor = 1.0;   // lambda: the loads are lambda times the scene's
  // Extra dead nodal forces, scaled by lambda like the scene's loads: a load imperfection
  // (solvers/analyses/continuation.h). Node 0 of the first beam is fixed and takes none.
  std::vector<NodalForce> extra_forces;
};

class Problem {
 public:
  Problem(const Scene& scene, const AssemblyOptions& options = {});
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  const Scene& scene() const { return scene_; }
  const AssemblyOptions& options() const { return options_; }
  const std::vector<Block>& blocks() const { return blocks_; }
  const std::vector<BeamLayout>& beams() const { return beams_; }
  const SupportModel& support() const { return support_; }
  const JointModel& joint(int k) const { return *joints_[k]; }
  const JointLayout& joint_layout(int k) const { return joint_layout_[k]; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  const std::vector<Term>& terms() const { return terms_; }
  // Groups for the four-lane element kernels (models/lanes.h): lane_group(t) is true when terms
  // t .. t + kLanes - 1 are interior elements (IsInteriorElement) that ShareLanes
  // (models/element.h). Groups are consecutive and do not overlap; computed once, read by the
  // tangent model's assembly and by ChainPotential.
  bool lane_group(size_t t) const { return t < lane_group_.size() && lane_group_[t] != 0; }
  const std::vector<NodalForce>& nodal_forces() const { return nodal_forces_; }
  const std::vector<EndMoment>& end_moments() const { return end_moments_; }
  // Every conservative moment, tip moments included, by node.
  const std::vector<NodalMoment>& nodal_moments() const { return nodal_moments_; }
  const VecX& x_ref() const { return x_ref_; }
  int num_parameters() const { return static_cast<int>(x_ref_.size()); }
  int tangent_size() const { return tangent_size_; }
  int total_elements() const;
  // Scales of the dimensionless equilibrium residual: the sum of the magnitudes of the applied
  // loads (forces, moments / length), or max EI / L^2 without loads; and the chain length.
  double force_scale() const { return force_scale_; }
  double length_scale() const { return length_scale_; }

 private:
  void AddBlocks();
  void BuildReference();
  void CollectLoads();
  void AddTerms();
  void GroupLanes();

  Scene scene_;
  AssemblyOptions options_;
  std::vector<Block> blocks_;
  std::vector<BeamLayout> beams_;
  SupportModel support_;
  std::vector<std::unique_ptr<JointModel>> joints_;
  std::vector<JointLayout> joint_layout_;
  std::vector<Term> terms_;
  std::vector<char> lane_group_;  // one per term
  std::vector<NodalForce> nodal_forces_;
  std::vector<EndMoment> end_moments_;
  std::vector<NodalMoment> nodal_moments_;
  VecX x_ref_;
  int tangent_size_ = 0;
  double force_scale_ = 1, length_scale_ = 1;
};

// A frame (position and orientation) of one node.
struct NodeFrame {
  Vec3 r_W;
  Quat q;
};

// Frames of nodes 0..N of every beam at x (forward kinematics through support and joints).
std::vector<std::vector<NodeFrame>> NodeFrames(const Problem& problem, const VecX& x);
// The same into *frames, reusing its storage (no allocation once it has the sizes).
void NodeFrames(const Problem& problem, const VecX& x, std::vector<std::vector<NodeFrame>>* frames);

// The ambient coordinates of the joint support at x (as JointCoordinates).
void SupportCoordinates(const Problem& problem, const VecX& x, double* coords);

// The ambient coordinates of joint k at x (JointModel's `coords`: its blocks' values in order,
// rotation quaternions normalised), into coords[0 .. joint(k).AmbientSize()).
void JointCoordinates(const Problem& problem, int k, const VecX& x, double* coords);
void JointCoordinates(const Problem& problem, int k, const double* x, double* coords);

// Retraction on the product manifold: x <- x (+) xi (positions and scalars add; quaternions
// q <- exp(omega) q, renormalised).
void Retract(const Problem& problem, const VecX& x, const VecX& xi_tangent, VecX* x_out);

// Largest deviation of a quaternion norm from 1 and largest violation of a slide bound.
double QuaternionDrift(const Problem& problem, const VecX& x);
double BoundViolation(const Problem& problem, const VecX& x);

template <typename T>
void SupportModel::Frame(const T* phi, T* r, T* q) const {
  r[0] = r[1] = r[2] = T(0);
  const T qr[4] = {T(q_ref.w()), T(q_ref.x()), T(q_ref.y()), T(q_ref.z())};
  if (type == SupportType::kClamp || phi == nullptr) {
    for (int i = 0; i < 4; ++i) q[i] = qr[i];
    return;
  }
  T q_rot[4];
  QuatAboutAxis(axis_index, T(sign) * phi[0], q_rot);
  QuatMul(qr, q_rot, q);
}

}  // namespace jb
