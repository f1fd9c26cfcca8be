// SPDX-License-Identifier: MIT
#include "solvers/methods/flow_metric.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/energy_model.h"
#include "solvers/measure/convergence.h"

namespace jb {

using Vec6 = Eigen::Matrix<double, 6, 1>;

FlowMetricWorkspace::FlowMetricWorkspace(const Problem& problem, FlowMetric metric)
    : problem_(problem), metric_(metric) {
  const double L = problem.length_scale();
  w_pos_ = 1.0 / (L * L);  // (dr / L)^2
  w_rot_ = 2.0;            // sum_j |omega x d_j|^2 = 2 |omega|^2
  BuildChain();
  Factor();
  buf_.resize(6, static_cast<int>(nodes_.size()));
  rel_.resize(problem.tangent_size());
  if (metric_ == FlowMetric::kStiffness) {
    stiffness_ = ReferenceStiffness(problem);
    stiffness_factor_ = std::make_unique<StiffnessFactor>(problem, stiffness_);
    FactorStiffness({});
  }
}

void FlowMetricWorkspace::FactorStiffness(const std::vector<int>& held) {
  stiffness_held_ = held;
  if (!stiffness_factor_->Factorize(stiffness_, held) || !stiffness_factor_->positive_definite())
    throw std::logic_error("the reference stiffness is not positive definite");
}

SparseMatrix FlowMetricWorkspace::Matrix(PatternView pattern) const {
  if (metric_ == FlowMetric::kStiffness) return stiffness_;
  SparseMatrix G = ZeroMatrixOn(pattern);
  auto add = [&](int i, int j, double v) {  // G(i, j) += v, lower triangle
    if (i < j) std::swap(i, j);
    G.valuePtr()[CheckedSlotOf(G, i, j, "the flow metric")] += v;
  };
  const int n = static_cast<int>(nodes_.size());
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) {
      add(nodes_[k].pos + c, nodes_[k].pos + c, w_pos_ * diag_[k]);
      add(nodes_[k].rot + c, nodes_[k].rot + c, w_rot_ * diag_[k]);
      if (k + 1 < n && off_[k] != 0) {
        add(nodes_[k + 1].pos + c, nodes_[k].pos + c, w_pos_ * off_[k]);
        add(nodes_[k + 1].rot + c, nodes_[k].rot + c, w_rot_ * off_[k]);
      }
    }
  for (const Coordinate& c : coordinates_) add(c.tangent, c.tangent, c.weight);
  return G;
}

// Unknown nodes in chain order, the tridiagonal A and the scalar coordinates.
void FlowMetricWorkspace::BuildChain() {
  const double L = problem_.length_scale();
  const auto& blocks = problem_.blocks();
  const int nb = static_cast<int>(problem_.beams().size());
  std::vector<int> first(nb);  // chain index of node 1 of each beam
  for (int b = 0; b < nb; ++b) {
    const BeamLayout& bl = problem_.beams()[b];
    first[b] = static_cast<int>(nodes_.size());
    for (int n = 1; n <= bl.elements; ++n)
      nodes_.push_back({blocks[bl.PositionBlock(n)].tangent_offset,
                        blocks[bl.QuaternionBlock(n)].tangent_offset});
  }
  const int n = static_cast<int>(nodes_.size());
  diag_ = VecX::Zero(n);
  off_ = VecX::Zero(std::max(n - 1, 0));
  // Element e of beam b joins chain nodes i0 (-1: the Dirichlet node 0 of beam 0; for b > 0 the
  // parent's last node, which precedes node 1 in chain order) and i1: lumped mass h / 2 to
  // each, and in h1 the stiffness 1 / h, dimensionless A = M / L + L K.
  for (int b = 0; b < nb; ++b) {
    const BeamLayout& bl = problem_.beams()[b];
    const double h = bl.h;
    const double k = metric_ == FlowMetric::kH1 ? L / h : 0.0;
    for (int e = 0; e < bl.elements; ++e) {
      const int i1 = first[b] + e;
      const int i0 = i1 - 1;  // -1 for the Dirichlet node, else the previous chain node
      diag_[i1] += 0.5 * h / L + k;
      if (i0 >= 0) {
        diag_[i0] += 0.5 * h / L + k;
        off_[i0] = -k;
      }
    }
  }
  // Scalar coordinates, weighted by the mass of the rigid motion of the chain downstream.
  std::vector<double> l_down(nb + 1, 0.0);
  for (int b = nb - 1; b >= 0; --b) l_down[b] = l_down[b + 1] + problem_.scene().beams[b].length;
  // One coordinate per tangent direction; rotations weigh as angles.
  auto add = [&](int block, int component, int first_node, int joint, int index, double length) {
    Coordinate c;
    c.block = block;
    c.tangent = blocks[block].tangent_offset + component;
    c.first_node = first_node;
    c.joint = joint;
    c.index = index;
    c.weight = blocks[block].kind == BlockKind::kSlide ? length / (L * L * L) : 2.0 * length / L;
    coordinates_.push_back(c);
  };
  const SupportModel& s = problem_.support();
  if (s.block >= 0) {
    add(s.block, 0, 0, -1, 0, l_down[0]);
    // q_0 = Rot_W(u_0, phi_0) q_ref; the l2 metric has J = I.
    if (metric_ == FlowMetric::kH1) coordinates_.back().T.tail<3>() = s.u0_W;
  }
  if (s.joint) {  // a ground joint: its coordinates move the whole chain
    int index = 0;
    for (int blk : s.coord_blocks)
      for (int c = 0; c < blocks[blk].tangent_size; ++c)
        add(blk, c, 0, kSupportJoint, index++, l_down[0]);
  }
  for (int j = 0; j < problem_.num_joints(); ++j) {
    int index = 0;
    for (int blk : problem_.joint_layout(j).coord_blocks)
      for (int c = 0; c < blocks[blk].tangent_size; ++c)
        add(blk, c, first[j + 1], j, index++, l_down[j + 1]);
  }
}

// A = L D L^T, L unit lower bidiagonal (the Thomas algorithm, once per problem).
void FlowMetricWorkspace::Factor() {
  const int n = static_cast<int>(diag_.size());
  l_ = VecX::Zero(n);
  inv_d_ = VecX::Zero(n);
  for (int k = 0; k < n; ++k) {
    double d = diag_[k];
    if (k > 0) {
      l_[k] = off_[k - 1] * inv_d_[k - 1];
      d -= l_[k] * off_[k - 1];
    }
    inv_d_[k] = 1.0 / d;
  }
}

void FlowMetricWorkspace::SolveA(double* y, int stride) const {
  const int n = static_cast<int>(diag_.size());
  for (int k = 1; k < n; ++k) y[k * stride] -= l_[k] * y[(k - 1) * stride];
  for (int k = 0; k < n; ++k) y[k * stride] *= inv_d_[k];
  for (int k = n - 2; k >= 0; --k) y[k * stride] -= l_[k + 1] * y[(k + 1) * stride];
}

std::vector<int> FlowMetricWorkspace::coordinate_blocks() const {
  std::vector<int> b;
  for (const Coordinate& c : coordinates_) b.push_back(c.block);
  return b;
}

// T_c: the tangent (dr, domega) of the joint's child frame per unit of coordinate c at x, by
// forward-mode differentiation of JointModel::ChildFrame (the joint's own kinematics).
void FlowMetricWorkspace::ChildFrameTangent(const VecX& x, Coordinate* c) const {
  const auto& blocks = problem_.blocks();
  if (c->joint == kSupportJoint) {  // the parent frame is fixed: (0, q_ref)
    const SupportModel& s = problem_.support();
    double c0[kMaxJointAmbient], dxi[kMaxJointTangent] = {};
    SupportCoordinates(problem_, x, c0);
    dxi[c->index] = 1.0;
    JetD coords[kMaxJointAmbient], r_C[3], q_C[4];
    SeedCoordinates(*s.joint, c0, dxi, coords);
    s.JointFrame(coords, r_C, q_C);
    double dq[4], qc[4], w[4];
    for (int i = 0; i < 4; ++i) dq[i] = q_C[i].v[0], qc[i] = q_C[i].a;
    qc[1] = -qc[1], qc[2] = -qc[2], qc[3] = -qc[3];
    QuatMul(dq, qc, w);
    for (int i = 0; i < 3; ++i) c->T[i] = r_C[i].v[0], c->T[3 + i] = 2.0 * w[1 + i];
    return;
  }
  const BeamLayout& parent = problem_.beams()[c->joint];
  const double* r = x.data() + blocks[parent.PositionBlock(parent.elements)].offset;
  const double* q = x.data() + blocks[parent.QuaternionBlock(parent.elements)].offset;
  double qn[4];
  QuatNormalize(q, qn);
  JetD r_P[3], q_P[4], coords[kMaxJointAmbient], r_C[3], q_C[4];
  for (int i = 0; i < 3; ++i) r_P[i] = JetD(r[i]);
  for (int i = 0; i < 4; ++i) q_P[i] = JetD(qn[i]);
  const JointModel& joint = problem_.joint(c->joint);
  double c0[kMaxJointAmbient], dxi[kMaxJointTangent] = {};
  JointCoordinates(problem_, c->joint, x, c0);
  dxi[c->index] = 1.0;
  SeedCoordinates(joint, c0, dxi, coords);
  joint.ChildFrame(r_P, q_P, coords, r_C, q_C);
  // omega = 2 vec(dq q^*) for q <- exp(omega) q.
  double dq[4], qc[4], w[4];
  for (int i = 0; i < 4; ++i) dq[i] = q_C[i].v[0], qc[i] = q_C[i].a;
  qc[1] = -qc[1], qc[2] = -qc[2], qc[3] = -qc[3];
  QuatMul(dq, qc, w);
  for (int i = 0; i < 3; ++i) c->T[i] = r_C[i].v[0], c->T[3 + i] = 2.0 * w[1 + i];
}

void FlowMetricWorkspace::SetPoint(const VecX& x, const std::vector<bool>& held) {
  std::vector<int> held_tangent;
  for (size_t i = 0; i < coordinates_.size(); ++i) {
    Coordinate& c = coordinates_[i];
    c.held = held[i];
    if (c.held) held_tangent.push_back(c.tangent);
    if (metric_ == FlowMetric::kH1 && c.joint != -1) ChildFrameTangent(x, &c);  // l2: J = I
  }
  if (metric_ == FlowMetric::kStiffness && held_tangent != stiffness_held_)
    FactorStiffness(held_tangent);
}

void FlowMetricWorkspace::RelativeInverse(const VecX& w, VecX* z) {
  z->resize(w.size());
  if (metric_ == FlowMetric::kStiffness) {  // J = I; held coordinates get 0
    *z = stiffness_factor_->ToTangent(stiffness_factor_->SolveScaled(w));
    return;
  }
  const int n = static_cast<int>(nodes_.size());
  for (int k = 0; k < n; ++k) {
    buf_.col(k).head<3>() = w.segment<3>(nodes_[k].pos);
    buf_.col(k).tail<3>() = w.segment<3>(nodes_[k].rot);
  }
  // J^{-T}: y_c = w_c + T_c . (sum of the node covectors downstream of c).
  Vec6 sum = Vec6::Zero();
  int c = static_cast<int>(coordinates_.size()) - 1;
  for (int k = n - 1; k >= 0; --k) {
    sum += buf_.col(k);
    for (; c >= 0 && coordinates_[c].first_node == k; --c) {
      const Coordinate& co = coordinates_[c];
      (*z)[co.tangent] = co.held ? 0.0 : (w[co.tangent] + co.T.dot(sum)) / co.weight;
    }
  }
  for (int r = 0; r < 6; ++r) {
    SolveA(buf_.data() + r, 6);
    buf_.row(r) /= r < 3 ? w_pos_ : w_rot_;
  }
  for (int k = 0; k < n; ++k) {
    z->segment<3>(nodes_[k].pos) = buf_.col(k).head<3>();
    z->segment<3>(nodes_[k].rot) = buf_.col(k).tail<3>();
  }
}

void FlowMetricWorkspace::FromRelative(const VecX& z, VecX* xi) const {
  if (xi != &z) *xi = z;
  Vec6 shift = Vec6::Zero();
  size_t c = 0;
  for (int k = 0; k < static_cast<int>(nodes_.size()); ++k) {
    for (; c < coordinates_.size() && coordinates_[c].first_node == k; ++c)
      if (!coordinates_[c].held) shift += coordinates_[c].T * z[coordinates_[c].tangent];
    xi->segment<3>(nodes_[k].pos) += shift.head<3>();
    xi->segment<3>(nodes_[k].rot) += shift.tail<3>();
  }
}

void FlowMetricWorkspace::ApplyInverse(const VecX& w, VecX* v) {
  RelativeInverse(w, &rel_);
  FromRelative(rel_, v);
}

void FlowMetricWorkspace::Apply(const VecX& v, VecX* w) {
  if (metric_ == FlowMetric::kStiffness) {
    *w = stiffness_.selfadjointView<Eigen::Lower>() * v;
    for (int i : stiffness_held_) (*w)[i] = 0;
    return;
  }
  const int n = static_cast<int>(nodes_.size());
  w->setZero(v.size());
  // J: psi_k = xi_k - shift_k.
  Vec6 shift = Vec6::Zero();
  size_t c = 0;
  for (int k = 0; k < n; ++k) {
    for (; c < coordinates_.size() && coordinates_[c].first_node == k; ++c)
      if (!coordinates_[c].held) shift += coordinates_[c].T * v[coordinates_[c].tangent];
    buf_.col(k).head<3>() = v.segment<3>(nodes_[k].pos) - shift.head<3>();
    buf_.col(k).tail<3>() = v.segment<3>(nodes_[k].rot) - shift.tail<3>();
  }
  // A (+) W, then J^T: w_c = W_c v_c - T_c . (sum of the node entries downstream).
  for (int r = 0; r < 6; ++r) {
    double prev = 0;
    for (int k = 0; k < n; ++k) {
      const double cur = buf_(r, k);
      double y = diag_[k] * cur;
      if (k > 0) y += off_[k - 1] * prev;
      if (k + 1 < n) y += off_[k] * buf_(r, k + 1);
      buf_(r, k) = y * (r < 3 ? w_pos_ : w_rot_);
      prev = cur;
    }
  }
  Vec6 sum = Vec6::Zero();
  int ci = static_cast<int>(coordinates_.size()) - 1;
  for (int k = n - 1; k >= 0; --k) {
    sum += buf_.col(k);
    w->segment<3>(nodes_[k].pos) = buf_.col(k).head<3>();
    w->segment<3>(nodes_[k].rot) = buf_.col(k).tail<3>();
    for (; ci >= 0 && coordinates_[ci].first_node == k; --ci) {
      const Coordinate& co = coordinates_[ci];
      (*w)[co.tangent] = co.held ? 0.0 : co.weight * v[co.tangent] - co.T.dot(sum);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The flow.

}  // namespace jb
