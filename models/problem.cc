// SPDX-License-Identifier: MIT
#include "models/problem.h"

#include <cmath>
#include <stdexcept>

#include "models/joints/joint_type.h"
#include "models/load_lumping.h"
#include "models/model_breaks.h"
#include "models/rotation.h"

namespace jb {
namespace {

// A joint's coordinates at the reference state: scalars 0, rotations the identity.
void ReferenceCoordinates(const JointModel& joint, double* coords) {
  for (int i = 0; i < joint.NumCoordinates(); ++i) {
    const int n = AmbientSize(joint.Kind(i));
    for (int c = 0; c < n; ++c) coords[c] = c == 0 && n == 4 ? 1.0 : 0.0;
    coords += n;
  }
}

BlockKind CoordinateBlockKind(CoordinateKind k) {
  switch (k) {
    case CoordinateKind::kAngle:
      return BlockKind::kAngle;
    case CoordinateKind::kSlide:
      return BlockKind::kSlide;
    case CoordinateKind::kRotation:
      return BlockKind::kQuaternion;
  }
  return BlockKind::kAngle;
}

Block MakeBlock(BlockKind kind, int& offset, int& tangent_offset) {
  Block b;
  b.kind = kind;
  b.size = kind == BlockKind::kPosition ? 3 : kind == BlockKind::kQuaternion ? 4 : 1;
  b.tangent_size = b.size == 4 ? 3 : b.size;
  b.offset = offset;
  b.tangent_offset = tangent_offset;
  offset += b.size;
  tangent_offset += b.tangent_size;
  return b;
}

Quat GetQuat(const double* q) { return Quat(q[0], q[1], q[2], q[3]).normalized(); }

// Reference frame of node n+1 from node n for a stress-free element of curvature u0: each
// element of the discrete reference state has zero strain under the chosen kinematics.
void NextReferenceNode(Kinematics kin, double h, const Vec3& u0, const Vec3& r, const Quat& q,
                       Vec3* r_next, Quat* q_next) {
  const Vec3 phi = h * u0;
  double q_rel[4];
  QuatExp(phi.data(), q_rel);
  const Quat rel(q_rel[0], q_rel[1], q_rel[2], q_rel[3]);
  *q_next = (q * rel).normalized();
  Vec3 v;
  if (kin == Kinematics::kMidpoint) {
    double half[4];
    QuatHalf(q_rel, half);
    v = (q * Quat(half[0], half[1], half[2], half[3])) * Vec3::UnitZ();
  } else {
    // r' = R_n T(phi) e3 with T(phi) = I + alpha hat(phi) + gamma hat(phi)^2.
    const double t = phi.norm();
    const double alpha = t < 1e-4 ? 0.5 - t * t / 24 : (1 - std::cos(t)) / (t * t);
    const double gamma = t < 1e-4 ? 1.0 / 6 - t * t / 120 : (t - std::sin(t)) / (t * t * t);
    const Vec3 e3 = Vec3::UnitZ();
    v = q * (e3 + alpha * phi.cross(e3) + gamma * phi.cross(phi.cross(e3)));
  }
  *r_next = r + h * v;
}

}  // namespace

Problem::Problem(const Scene& scene, const AssemblyOptions& options)
    : scene_(scene), options_(options) {
  if (scene_.beams.empty()) throw std::invalid_argument("a scene needs at least one beam");
  if (scene_.joints.size() + 1 != scene_.beams.size())
    throw std::invalid_argument("a chain of B beams needs B - 1 joints");
  BuildReference();
  AddBlocks();
  CollectLoads();
  AddTerms();
  GroupLanes();
}

void Problem::GroupLanes() {
  lane_group_.assign(terms_.size(), 0);
  for (size_t t = 0; t + kLanes <= terms_.size();) {
    bool shared = true;
    for (int k = 0; k < kLanes && shared; ++k)
      shared = IsInteriorElement(terms_[t + k]) && ShareLanes(terms_[t].data, terms_[t + k].data);
    if (shared) {
      lane_group_[t] = 1;
      t += kLanes;
    } else {
      ++t;
    }
  }
}

int Problem::total_elements() const {
  int n = 0;
  for (const auto& b : beams_) n += b.elements;
  return n;
}

// The reference configuration, node by node through the chain, and the joints' models (each
// needs its parent's reference end frame).
void Problem::BuildReference() {
  for (size_t b = 0; b < scene_.beams.size(); ++b) {
    BeamLayout bl;
    const BeamSpec& bs = scene_.beams[b];
    bl.elements = options_.elements_override > 0 ? options_.elements_override : bs.elements;
    bl.h = bs.length / bl.elements;
    Vec3 r = Vec3::Zero();
    Quat q = Quat(bs.rotation).normalized();  // the first beam's frame at the support
    if (b > 0) {
      const BeamLayout& parent = beams_[b - 1];
      const Vec3 rP = parent.r_ref.back();
      const Quat qP = parent.q_ref.back();
      joints_.push_back(MakeJointModel(scene_.joints[b - 1], qP, bs.rotation));
      const JointModel& joint = *joints_.back();
      if (joint.TangentSize() > kMaxJointTangent || joint.AmbientSize() > kMaxJointAmbient)
        throw std::invalid_argument(
            "joint " + std::to_string(b - 1) + " (" + scene_.joints[b - 1].type + ") has " +
            std::to_string(joint.TangentSize()) + " tangent coordinates; at most " +
            std::to_string(kMaxJointTangent) + " are supported");
      double zero[kMaxJointAmbient], qPa[4], qC[4];
      ReferenceCoordinates(joint, zero);
      QuatToArray(qP, qPa);
      joint.ChildFrame(rP.data(), qPa, zero, r.data(), qC);
      q = GetQuat(qC);
    }
    bl.r_ref.assign(1, r);
    bl.q_ref.assign(1, q);
    for (int n = 0; n < bl.elements; ++n) {
      Vec3 rn;
      Quat qn;
      NextReferenceNode(scene_.kinematics, bl.h, bs.section.curvature0, bl.r_ref.back(),
                        bl.q_ref.back(), &rn, &qn);
      bl.r_ref.push_back(rn);
      bl.q_ref.push_back(qn);
    }
    beams_.push_back(bl);
  }
}

// The unknowns in chain order: the pivot support's angle, then per beam its joint's coordinates
// (as its model declares them: kinds and bounds) and its nodes 1..N, at the reference state.
void Problem::AddBlocks() {
  int offset = 0, tangent = 0;
  // Sized once (capacity doubling would hold up to twice the blocks at 1e5 elements): two per
  // node, at most kMaxJointTangent per joint and per support, and the pivot support's angle.
  size_t num_blocks = 1 + kMaxJointTangent * scene_.beams.size();
  for (const BeamSpec& b : scene_.beams) num_blocks += 2 * (b.elements + 1);
  blocks_.reserve(num_blocks);
  const SupportSpec& sup = scene_.support;
  support_.type = sup.type;
  const Mat3 R0 = scene_.beams[0].rotation;
  support_.q_ref = Quat(R0).normalized();
  if (sup.type == SupportType::kPivot) {
    // (9): d_{j0}(0) = u_0 for the reference director most aligned with u_0.
    const Vec3 c = R0.transpose() * sup.axis_W;
    int j0 = 0;
    for (int j = 1; j < 3; ++j)
      if (std::abs(c[j]) > std::abs(c[j0])) j0 = j;
    support_.axis_index = j0;
    support_.sign = c[j0] >= 0 ? 1.0 : -1.0;
    support_.u0_W = support_.sign * R0.col(j0);
    support_.block = static_cast<int>(blocks_.size());
    blocks_.push_back(MakeBlock(BlockKind::kAngle, offset, tangent));
  }
  if (sup.type == SupportType::kJoint) {
    support_.joint = MakeJointModel(sup.joint, support_.q_ref, Mat3::Identity());
    const JointModel& joint = *support_.joint;
    if (joint.TangentSize() > kMaxJointTangent || joint.AmbientSize() > kMaxJointAmbient)
      throw std::invalid_argument(
          "the support (" + sup.joint.type + ") has " + std::to_string(joint.TangentSize()) +
          " tangent coordinates; at most " + std::to_string(kMaxJointTangent) + " are supported");
    for (int i = 0; i < joint.NumCoordinates(); ++i) {
      Block blk = MakeBlock(CoordinateBlockKind(joint.Kind(i)), offset, tangent);
      if (blk.kind != BlockKind::kQuaternion) {
        blk.lower = joint.LowerBound(i);
        blk.upper = joint.UpperBound(i);
      }
      support_.coord_blocks.push_back(static_cast<int>(blocks_.size()));
      blocks_.push_back(blk);
    }
  }
  for (size_t b = 0; b < beams_.size(); ++b) {
    if (b > 0) {
      JointLayout jl;
      jl.parent = static_cast<int>(b) - 1;
      const JointModel& joint = *joints_[b - 1];
      for (int i = 0; i < joint.NumCoordinates(); ++i) {
        Block blk = MakeBlock(CoordinateBlockKind(joint.Kind(i)), offset, tangent);
        if (blk.kind != BlockKind::kQuaternion) {
          blk.lower = joint.LowerBound(i);
          blk.upper = joint.UpperBound(i);
        }
        jl.coord_blocks.push_back(static_cast<int>(blocks_.size()));
        blocks_.push_back(blk);
      }
      joint_layout_.push_back(jl);
    }
    BeamLayout& bl = beams_[b];
    bl.first_block = static_cast<int>(blocks_.size());
    for (int n = 1; n <= bl.elements; ++n) {
      blocks_.push_back(MakeBlock(BlockKind::kPosition, offset, tangent));
      blocks_.push_back(MakeBlock(BlockKind::kQuaternion, offset, tangent));
    }
  }
  x_ref_ = VecX::Zero(offset);
  tangent_size_ = tangent;
  for (const Block& b : blocks_)  // rotation coordinates at the identity (nodes set below)
    if (b.kind == BlockKind::kQuaternion) x_ref_[b.offset] = 1.0;
  for (const BeamLayout& bl : beams_) {
    for (int n = 1; n <= bl.elements; ++n) {
      x_ref_.segment<3>(blocks_[bl.PositionBlock(n)].offset) = bl.r_ref[n];
      QuatToArray(bl.q_ref[n], x_ref_.data() + blocks_[bl.QuaternionBlock(n)].offset);
    }
  }
}

void Problem::CollectLoads() {
  const double lambda = options_.load_factor;
  double magnitude = 0;
  for (const LoadSpec& l : scene_.loads) {
    const BeamLayout& bl = beams_[l.beam];
    const Vec3 v = lambda * l.value_W;
    switch (l.type) {
      case LoadType::kTipForce:
        nodal_forces_.push_back({l.beam, bl.elements, v});
        magnitude += v.norm();
        break;
      case LoadType::kDistributedForce:
      case LoadType::kDistributedMoment: {  // consistent lumping, models/load_lumping.h
        const std::vector<Vec3> D = LumpedDensity(l, scene_.beams[l.beam].length, bl.elements);
        double total = 0;
        for (int n = 0; n <= bl.elements; ++n) {
          if (l.type == LoadType::kDistributedForce)
            nodal_forces_.push_back({l.beam, n, lambda * D[n]});
          else
            nodal_moments_.push_back({l.beam, n, lambda * D[n]});
          total += lambda * D[n].norm();
        }
        magnitude += l.type == LoadType::kDistributedForce ? total : total / scene_.TotalLength();
        break;
      }
      case LoadType::kTipMoment:
        end_moments_.push_back({l.beam, v});
        nodal_moments_.push_back({l.beam, bl.elements, v});
        magnitude += v.norm() / scene_.TotalLength();
        break;
    }
  }
  for (const NodalForce& f : options_.extra_forces)
    if (f.beam > 0 || f.node > 0) nodal_forces_.push_back({f.beam, f.node, lambda * f.F_W});
  length_scale_ = scene_.TotalLength();
  double stiff = 0;
  for (const auto& b : scene_.beams) stiff = std::max(stiff, b.section.D().maxCoeff());
  force_scale_ = magnitude > 0 ? magnitude : stiff / (length_scale_ * length_scale_);
}

void Problem::AddTerms() {
  const int nb = static_cast<int>(beams_.size());
  size_t num_terms = 1 + nb;  // the support's, one per joint, one per element
  for (const BeamLayout& bl : beams_) num_terms += bl.elements;
  terms_.reserve(num_terms);
  // Forces at each node and suffix sums downstream (static determinacy, docs/design.md).
  std::vector<std::vector<Vec3>> F(nb);
  for (int b = 0; b < nb; ++b) F[b].assign(beams_[b].elements + 1, Vec3::Zero());
  for (const NodalForce& f : nodal_forces_) F[f.beam][f.node] += f.F_W;
  // Conservative moments at each node (tip moments at the last one), and the sum of those on
  // the beams after b: an element carries the moments at the nodes after it and downstream, a
  // joint (or the support) every moment of its child beam and downstream (potential -M . Theta,
  // Theta the rotation accumulated up to the node).
  std::vector<std::vector<Vec3>> Mn(nb);
  for (int b = 0; b < nb; ++b) Mn[b].assign(beams_[b].elements + 1, Vec3::Zero());
  for (const NodalMoment& m : nodal_moments_) Mn[m.beam][m.node] += m.M_W;
  std::vector<Vec3> after(nb + 1, Vec3::Zero()), moment_after(nb + 1, Vec3::Zero());
  for (int b = nb - 1; b >= 0; --b) {
    after[b] = after[b + 1];
    moment_after[b] = moment_after[b + 1];
    if (b + 1 < nb) {
      for (const Vec3& f : F[b + 1]) after[b] += f;
      for (const Vec3& m : Mn[b + 1]) moment_after[b] += m;
    }
  }
  // Support term: the pivot support turns everything by phi_0 about u_0; a joint support is a
  // joint that transmits every load.
  if (support_.type == SupportType::kPivot ||
      (support_.type == SupportType::kJoint && !support_.coord_blocks.empty())) {
    Term t;
    t.kind = TermKind::kSupport;
    t.blocks = support_.type == SupportType::kPivot ? std::vector<int>{support_.block}
                                                    : support_.coord_blocks;
    t.load.M_W = moment_after[0];
    for (const Vec3& m : Mn[0]) t.load.M_W += m;
    for (const Vec3& f : F[0]) t.load.n_W += f;
    t.load.n_W += after[0];
    terms_.push_back(t);
  }
  for (int b = 0; b < nb; ++b) {
    const BeamLayout& bl = beams_[b];
    const BeamSpec& bs = scene_.beams[b];
    if (b > 0) {
      JointLayout& jl = joint_layout_[b - 1];
      jl.load.n_W = after[b - 1];
      jl.load.M_W = moment_after[b - 1];
      if (!jl.coord_blocks.empty()) {
        Term t;
        t.kind = TermKind::kJoint;
        t.joint = b - 1;
        t.blocks = {beams_[b - 1].QuaternionBlock(beams_[b - 1].elements)};
        t.blocks.insert(t.blocks.end(), jl.coord_blocks.begin(), jl.coord_blocks.end());
        t.load = jl.load;
        terms_.push_back(t);
      }
    }
    Vec3 n = after[b], M = moment_after[b];
    for (int e = bl.elements - 1; e >= 0; --e) {
      n += F[b][e + 1];
      M += Mn[b][e + 1];
    }
    // n is now the force carried by element 0; walk forward, removing node loads.
    for (int e = 0; e < bl.elements; ++e) {
      Term t;
      t.kind = TermKind::kElement;
      t.beam = b;
      t.element = e;
      t.data.h = bl.h;
      t.data.C = bs.section.C();
      if (g_model_breaks.shear_energy) t.data.C.head<2>().setZero();  // a test's break
      t.data.D = bs.section.D();
      t.data.u0 = bs.section.curvature0;
      t.data.n_W = n;
      t.data.M_W = M;
      t.data.kinematics = scene_.kinematics;
      if (e > 0) {
        t.blocks = {bl.PositionBlock(e), bl.QuaternionBlock(e)};
      } else if (b == 0) {
        if (support_.type == SupportType::kPivot) t.blocks = {support_.block};
        if (support_.type == SupportType::kJoint) t.blocks = support_.coord_blocks;
      } else {
        const BeamLayout& p = beams_[b - 1];
        t.blocks = {p.PositionBlock(p.elements), p.QuaternionBlock(p.elements)};
        const auto& cb = joint_layout_[b - 1].coord_blocks;
        t.blocks.insert(t.blocks.end(), cb.begin(), cb.end());
      }
      t.blocks.push_back(bl.PositionBlock(e + 1));
      t.blocks.push_back(bl.QuaternionBlock(e + 1));
      if (e == 0 && b > 0) t.joint = b - 1;
      terms_.push_back(t);
      n -= F[b][e + 1];
      M -= Mn[b][e + 1];
    }
  }
}

std::vector<std::vector<NodeFrame>> NodeFrames(const Problem& problem, const VecX& x) {
  std::vector<std::vector<NodeFrame>> frames;
  NodeFrames(problem, x, &frames);
  return frames;
}

void NodeFrames(const Problem& problem, const VecX& x,
                std::vector<std::vector<NodeFrame>>* frames_out) {
  std::vector<std::vector<NodeFrame>>& frames = *frames_out;
  frames.resize(problem.beams().size());
  for (auto& f : frames) f.clear();  // keeps the capacity: no allocation when reused
  const auto& blocks = problem.blocks();
  for (size_t b = 0; b < frames.size(); ++b) {
    const BeamLayout& bl = problem.beams()[b];
    frames[b].reserve(bl.elements + 1);
    NodeFrame f0;
    double r[3], q[4];
    if (b == 0) {
      const SupportModel& s = problem.support();
      if (s.joint) {
        double coords[kMaxJointAmbient];
        SupportCoordinates(problem, x, coords);
        s.JointFrame(coords, r, q);
      } else {
        const double* phi = s.block >= 0 ? x.data() + blocks[s.block].offset : nullptr;
        s.Frame(phi, r, q);
      }
    } else {
      const NodeFrame& p = frames[b - 1].back();
      double qP[4];
      QuatToArray(p.q, qP);
      double coords[kMaxJointAmbient];
      JointCoordinates(problem, static_cast<int>(b) - 1, x, coords);
      problem.joint(static_cast<int>(b) - 1).ChildFrame(p.r_W.data(), qP, coords, r, q);
    }
    f0.r_W = Vec3(r[0], r[1], r[2]);
    f0.q = GetQuat(q);
    frames[b].push_back(f0);
    for (int n = 1; n <= bl.elements; ++n) {
      NodeFrame f;
      f.r_W = x.segment<3>(blocks[bl.PositionBlock(n)].offset);
      f.q = GetQuat(x.data() + blocks[bl.QuaternionBlock(n)].offset);
      frames[b].push_back(f);
    }
  }
}

void JointCoordinates(const Problem& problem, int k, const double* x, double* coords) {
  const double* p[kMaxJointAmbient];
  const auto& cb = problem.joint_layout(k).coord_blocks;
  for (size_t i = 0; i < cb.size(); ++i) p[i] = x + problem.blocks()[cb[i]].offset;
  GatherCoordinates(problem.joint(k), p, coords);
}

void SupportCoordinates(const Problem& problem, const VecX& x, double* coords) {
  const double* p[kMaxJointAmbient];
  const auto& cb = problem.support().coord_blocks;
  for (size_t i = 0; i < cb.size(); ++i) p[i] = x.data() + problem.blocks()[cb[i]].offset;
  GatherCoordinates(*problem.support().joint, p, coords);
}

void JointCoordinates(const Problem& problem, int k, const VecX& x, double* coords) {
  JointCoordinates(problem, k, x.data(), coords);
}

void Retract(const Problem& problem, const VecX& x, const VecX& xi, VecX* x_out) {
  *x_out = x;
  for (const Block& b : problem.blocks()) {
    if (b.kind == BlockKind::kQuaternion) {
      double dq[4], out[4];
      QuatExp(xi.data() + b.tangent_offset, dq);
      QuatMul(dq, x.data() + b.offset, out);
      QuatNormalize(out, x_out->data() + b.offset);
    } else {
      for (int i = 0; i < b.size; ++i) (*x_out)[b.offset + i] += xi[b.tangent_offset + i];
    }
  }
}

double QuaternionDrift(const Problem& problem, const VecX& x) {
  double d = 0;
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kQuaternion)
      d = std::max(d, std::abs(x.segment<4>(b.offset).norm() - 1.0));
  return d;
}

double BoundViolation(const Problem& problem, const VecX& x) {
  double d = 0;
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kSlide)
      d = std::max({d, x[b.offset] - b.upper, b.lower - x[b.offset]});
  return d;
}

}  // namespace jb
