// SPDX-License-Identifier: MIT
#include "models/chord_retraction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/lanes.h"
#include "models/model_breaks.h"
#include "models/rotation.h"

namespace jb {
namespace {

// The node blocks of the curvature term of a chord (header): the 3 x 3 blocks of H's lower
// triangle at rows `row` and columns `col` of the tangent (row == col: a diagonal block, its
// lower half; row > col: the whole block). The constructor checks every pair against the
// pattern; AddBlock then adds without a check per entry.
struct NodeBlock {
  int row, col;
};

// The blocks of chord c: (omega_prev, omega_prev), (omega, omega) and the off-diagonal block
// in the lower triangle, or (omega, omega) alone for the first chord of a beam (node 0 is not an
// unknown). Returns how many.
int ChordBlocks(int omega_prev, int omega, NodeBlock blocks[3]) {
  if (omega_prev < 0) {
    blocks[0] = {omega, omega};
    return 1;
  }
  blocks[0] = {omega_prev, omega_prev};
  blocks[1] = {omega, omega};
  blocks[2] = {std::max(omega, omega_prev), std::min(omega, omega_prev)};
  return 3;
}

// A symmetric 3 x 3 matrix, entry (r, c) at a[r][c] in both triangles: plain scalars, so that
// the blocks below read registers (an Eigen Mat3 built in pieces on the stack and read back as
// vectors cost a failed store forwarding per chord, the hottest instruction of AddCurvature).
struct Sym3 {
  double a[3][3];
};

// Column c of A from row r0 on, added to the run of slots starting at v.
inline void AddRun(double* v, const Sym3& A, int c, int r0) {
  for (int r = r0; r < 3; ++r) v[r - r0] += A.a[r][c];
}

// H(block) += A (on a diagonal block its lower half), by columns: a column of a chain's
// pattern holds consecutive rows, so its three rows are one contiguous run.
inline void AddBlock(PatternView p, double* values, NodeBlock b, const Sym3& A) {
  for (int c = 0; c < 3; ++c) {
    const ColumnSlots slot(p, b.col + c);
    const int r0 = b.row == b.col ? c : 0;
    if (slot.consecutive) {
      AddRun(values + slot(b.row + r0), A, c, r0);
    } else {
      for (int r = r0; r < 3; ++r) {
        const int k = slot(b.row + r);  // -1 only for a matrix off the constructor's pattern
        if (k < 0) throw std::logic_error("ChordRetraction::AddCurvature: H is not on its pattern");
        values[k] += A.a[r][c];
      }
    }
  }
}

}  // namespace

ChordRetraction::ChordRetraction(const Problem& problem, PatternView pattern)
    : problem_(problem), pattern_rows_(pattern.n), pattern_nonzeros_(pattern.nonZeros()) {
  const auto& blocks = problem.blocks();
  size_t num_chords = 0;
  for (const BeamLayout& bl : problem.beams()) num_chords += bl.elements;
  chords_.reserve(num_chords);
  for (size_t b = 0; b < problem.beams().size(); ++b) {
    const BeamLayout& bl = problem.beams()[b];
    for (int n = 1; n <= bl.elements; ++n) {
      Chord c;
      c.beam = static_cast<int>(b);
      c.node = n;
      c.position = blocks[bl.PositionBlock(n)].tangent_offset;
      c.omega = blocks[bl.QuaternionBlock(n)].tangent_offset;
      c.omega_prev = n > 1 ? blocks[bl.QuaternionBlock(n - 1)].tangent_offset : -1;
      NodeBlock nb[3];  // every pair AddCurvature writes is on the pattern
      c.runs = true;
      for (int i = 0, m = ChordBlocks(c.omega_prev, c.omega, nb); i < m; ++i)
        for (int col = 0; col < 3; ++col) {
          const int r0 = nb[i].row == nb[i].col ? col : 0;
          for (int row = r0; row < 3; ++row)
            CheckedSlotOf(pattern, nb[i].row + row, nb[i].col + col, "ChordRetraction");
          const ColumnSlots slot(pattern, nb[i].col + col);
          c.runs = c.runs && slot.consecutive;
          c.run[i][col] = slot.consecutive ? slot(nb[i].row + r0) : -1;
        }
      chords_.push_back(c);
    }
  }
}

namespace {

using Jet1 = ceres::Jet<double, 1>;

// The map P(q0, q1) from an element's axial-shear strain v (unit length) to its chord, as
// what both directions need (models/element.h, (4)): midpoint c = R(q_e) v, q_e the mean
// rotation; helicoidal c = R(q0) T(phi) v = R(q0) T(-phi)^T v, phi = log(q0^-1 q1).
template <typename T>
struct ChordMap {
  T q[4];    // q_e (midpoint) or q0 (helicoidal)
  T phi[3];  // helicoidal only
};

template <typename T>
ChordMap<T> MakeChordMap(Kinematics kin, const T* q0, const T* q1) {
  ChordMap<T> m;
  T q0c[4], q_rel[4];
  QuatConj(q0, q0c);
  QuatMul(q0c, q1, q_rel);
  if (q_rel[0] < T(0))
    for (int i = 0; i < 4; ++i) q_rel[i] = -q_rel[i];
  if (kin == Kinematics::kMidpoint) {
    T half[4];
    QuatHalf(q_rel, half);
    QuatMul(q0, half, m.q);
  } else {
    for (int i = 0; i < 4; ++i) m.q[i] = q0[i];
    QuatLog(q_rel, m.phi);
  }
  return m;
}

// c = P v.
template <typename T>
void ApplyChordMap(Kinematics kin, const ChordMap<T>& m, const T* v, T* c) {
  if (kin == Kinematics::kMidpoint) {
    QuatRotate(m.q, v, c);
  } else {
    T minus[3], a[3];
    for (int i = 0; i < 3; ++i) minus[i] = -m.phi[i];
    ApplyTransposeT(minus, v, a);  // T(phi) v = T(-phi)^T v
    QuatRotate(m.q, a, c);
  }
}

// v = P^-1 c.
template <typename T>
void InvertChordMap(Kinematics kin, const ChordMap<T>& m, const T* c, T* v) {
  if (kin == Kinematics::kMidpoint) {
    QuatRotateInverse(m.q, c, v);
  } else {
    T a[3];
    QuatRotateInverse(m.q, c, a);
    ApplyInverseT(m.phi, a, v);
  }
}

template <typename T, typename J>
ChordMap<T> ValueOf(Kinematics kin, const ChordMap<J>& m) {
  ChordMap<T> out;
  for (int i = 0; i < 4; ++i) out.q[i] = m.q[i].a;
  if (kin != Kinematics::kMidpoint)
    for (int i = 0; i < 3; ++i) out.phi[i] = m.phi[i].a;
  return out;
}

// A value and its derivative along the step on four lanes (models/lanes.h): the chord maps of
// four elements at once, with the arithmetic of ceres::Jet<double, 1> to rounding (FMA
// contraction, and sqrt and atan2 divide where Jet multiplies by a reciprocal: a few ulps).
struct Dual4 {
  Lanes a, d;
  Dual4() = default;
  Dual4(double x) : a(x), d(0.0) {}  // NOLINT: implicit, as a scalar
  Dual4(const Lanes& x, const Lanes& y) : a(x), d(y) {}
};
inline Dual4 operator+(const Dual4& x, const Dual4& y) { return {x.a + y.a, x.d + y.d}; }
inline Dual4 operator-(const Dual4& x, const Dual4& y) { return {x.a - y.a, x.d - y.d}; }
inline Dual4 operator-(const Dual4& x) { return {-x.a, -x.d}; }
inline Dual4 operator*(const Dual4& x, const Dual4& y) {
  return {x.a * y.a, x.a * y.d + x.d * y.a};
}
inline Dual4 operator/(const Dual4& x, const Dual4& y) {
  const Lanes inv = Lanes(1.0) / y.a, q = x.a * inv;
  return {q, (x.d - q * y.d) * inv};
}
inline LaneMask operator<(const Dual4& x, const Dual4& y) { return x.a < y.a; }
inline LaneMask operator>(const Dual4& x, const Dual4& y) { return x.a > y.a; }
inline Dual4 sqrt(const Dual4& x) {
  const Lanes r = sqrt(x.a);
  return {r, x.d / (Lanes(2.0) * r)};
}
inline Dual4 sin(const Dual4& x) { return {sin(x.a), cos(x.a) * x.d}; }
inline Dual4 cos(const Dual4& x) { return {cos(x.a), -sin(x.a) * x.d}; }
inline Dual4 atan2(const Dual4& y, const Dual4& x) {
  return {atan2(y.a, x.a), (x.a * y.d - y.a * x.d) / (x.a * x.a + y.a * y.a)};
}

// The inputs of one element's chord increment: its two nodes' rotations at x and after the
// step, their rates along the step, and its chord at x.
struct ChordInputs {
  const double *qa_old, *qa_new, *dqa, *qb_old, *qb_new, *dqb, *chord;
};

// The value, derivative and constant of both dual types: Jet1 on double (one element) and Dual4
// on Lanes (four elements).
inline double Value(const Jet1& x) { return x.a; }
inline double Derivative(const Jet1& x) { return x.v[0]; }
inline Jet1 Constant(double x) { return Jet1(x); }
inline const Lanes& Value(const Dual4& x) { return x.a; }
inline const Lanes& Derivative(const Dual4& x) { return x.d; }
inline Dual4 Constant(const Lanes& x) { return Dual4(x, Lanes(0.0)); }

// An element's increment (c' - c) - dc from its rotations at x with their rates along the step
// (qa, qb: one forward-mode direction), its rotations after the step and its chord c at x: the
// chord map at x with its derivative, v = P^-1 c from its value and dc from its derivative, then
// the map at the new rotations. V a value type (double, Lanes), D its dual (Jet1, Dual4).
template <typename V, typename D>
void ChordIncrementOf(Kinematics kin, const D* qa, const D* qb, const V* qa_new, const V* qb_new,
                      const V* chord, V* delta) {
  const ChordMap<D> old_map = MakeChordMap(kin, qa, qb);
  V v[3], c_new[3];
  InvertChordMap(kin, ValueOf<V>(kin, old_map), chord, v);
  D vj[3], jc[3];
  for (int i = 0; i < 3; ++i) vj[i] = Constant(v[i]);
  ApplyChordMap(kin, old_map, vj, jc);
  ApplyChordMap(kin, MakeChordMap(kin, qa_new, qb_new), v, c_new);
  for (int i = 0; i < 3; ++i) delta[i] = (c_new[i] - Value(jc[i])) - Derivative(jc[i]);
}

// One element's increment.
void ChordIncrement(Kinematics kin, const ChordInputs& c, double* delta) {
  Jet1 ja[4], jb4[4];
  for (int i = 0; i < 4; ++i) {
    ja[i] = Jet1(c.qa_old[i], 0);
    ja[i].v[0] = c.dqa[i];
    jb4[i] = Jet1(c.qb_old[i], 0);
    jb4[i].v[0] = c.dqb[i];
  }
  ChordIncrementOf<double, Jet1>(kin, ja, jb4, c.qa_new, c.qb_new, c.chord, delta);
}

// Four elements' increments in the lanes, the same computation on four elements at once. False
// when a branch of the maps falls differently on the lanes (LanesDiverged): nothing is then
// written.
bool ChordIncrements4(Kinematics kin, const ChordInputs (&in)[kLanes], double (*delta)[3]) {
  Dual4 ja[4], jb4[4];
  Lanes qa_new[4], qb_new[4], chord[3];
  for (int k = 0; k < kLanes; ++k) {
    const ChordInputs& c = in[k];
    for (int i = 0; i < 4; ++i) {
      ja[i].a.v[k] = c.qa_old[i];
      ja[i].d.v[k] = c.dqa[i];
      jb4[i].a.v[k] = c.qb_old[i];
      jb4[i].d.v[k] = c.dqb[i];
      qa_new[i].v[k] = c.qa_new[i];
      qb_new[i].v[k] = c.qb_new[i];
    }
    for (int i = 0; i < 3; ++i) chord[i].v[k] = c.chord[i];
  }
  ResetLanesDiverged();
  Lanes d[3];
  ChordIncrementOf<Lanes, Dual4>(kin, ja, jb4, qa_new, qb_new, chord, d);
  if (LanesDiverged()) return false;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < kLanes; ++k) delta[k][i] = d[i].v[k];
  return true;
}

// d/dt exp(t omega) q at t = 0: [0, omega / 2] q.
void QuatRate(const double* omega, const double* q, double* dq) {
  const double w[4] = {0, 0.5 * omega[0], 0.5 * omega[1], 0.5 * omega[2]};
  QuatMul(w, q, dq);
}

}  // namespace

// flatten: the quaternion helpers on Jet<1> inlined too (GCC kept QuatMul<Jet<1>> out of line,
// 12 % of the retraction's samples; IterationPart/retract/1024 105-108 us against 116-136 us,
// alternating the two builds).
[[gnu::flatten]] void ChordRetraction::Retract(const VecX& x, const VecX& xi, VecX* x_out) const {
  const Problem& p = problem_;
  const auto& blocks = p.blocks();
  const Kinematics kin = p.scene().kinematics;
  // Rotations and scalars first (as models/problem.h); positions below, beam by beam.
  jb::Retract(p, x, xi, x_out);
  NodeFrames(p, x, &frames_);
  const std::vector<std::vector<NodeFrame>>& old_frames = frames_;
  size_t k = 0;
  for (size_t b = 0; b < p.beams().size(); ++b) {
    const BeamLayout& bl = p.beams()[b];
    // Start of the beam: the exact new frame, the first-order increments dr_0, dq_0.
    Vec3 start_shift = Vec3::Zero();
    double q0_new[4], dq0[4] = {0, 0, 0, 0};
    QuatToArray(old_frames[b][0].q, q0_new);
    if (b == 0 && p.support().joint) {  // a ground joint: its child frame at new coordinates
      const SupportModel& s = p.support();
      const JointModel& joint = *s.joint;
      double c_new[kMaxJointAmbient], c_old[kMaxJointAmbient], dxi[kMaxJointTangent], r_new[3];
      SupportCoordinates(p, *x_out, c_new);
      SupportCoordinates(p, x, c_old);
      s.JointFrame(c_new, r_new, q0_new);
      size_t t = 0;
      for (int blk : s.coord_blocks)
        for (int c = 0; c < blocks[blk].tangent_size; ++c)
          dxi[t++] = xi[blocks[blk].tangent_offset + c];
      JetD cJ[kMaxJointAmbient], rC[3], qC[4];
      SeedCoordinates(joint, c_old, dxi, cJ);
      s.JointFrame(cJ, rC, qC);
      const Vec3 r0 = old_frames[b][0].r_W;
      for (int i = 0; i < 3; ++i) start_shift[i] = (r_new[i] - r0[i]) - rC[i].v[0];
      for (int i = 0; i < 4; ++i) dq0[i] = qC[i].v[0];
    } else if (b == 0) {
      const SupportModel& s = p.support();
      if (s.block >= 0) {
        double r_unused[3];
        s.Frame(x_out->data() + blocks[s.block].offset, r_unused, q0_new);
        Jet1 phi(x[blocks[s.block].offset], 0), r[3], q[4];
        phi.v[0] = xi[blocks[s.block].tangent_offset];
        s.Frame(&phi, r, q);
        for (int i = 0; i < 4; ++i) dq0[i] = q[i].v[0];
      }
    } else {
      const BeamLayout& pl = p.beams()[b - 1];
      const int last = pl.elements;
      const int jr = blocks[pl.PositionBlock(last)].offset;
      const int jq = blocks[pl.QuaternionBlock(last)].offset;
      const int tr = blocks[pl.PositionBlock(last)].tangent_offset;
      const int tq = blocks[pl.QuaternionBlock(last)].tangent_offset;
      const auto& cb = p.joint_layout(static_cast<int>(b) - 1).coord_blocks;
      const JointModel& joint = p.joint(static_cast<int>(b) - 1);
      double coords[kMaxJointAmbient], r_new[3];
      JointCoordinates(p, static_cast<int>(b) - 1, *x_out, coords);
      joint.ChildFrame(x_out->data() + jr, x_out->data() + jq, coords, r_new, q0_new);
      JetD rP[3], qP[4], cJ[kMaxJointAmbient], rC[3], qC[4];
      double dq[4];
      QuatRate(xi.data() + tq, x.data() + jq, dq);
      for (int i = 0; i < 3; ++i) {
        rP[i] = JetD(x[jr + i]);
        rP[i].v[0] = xi[tr + i];
      }
      for (int i = 0; i < 4; ++i) {
        qP[i] = JetD(x[jq + i]);
        qP[i].v[0] = dq[i];
      }
      double c_old[kMaxJointAmbient], dxi[kMaxJointTangent];
      JointCoordinates(p, static_cast<int>(b) - 1, x, c_old);
      for (size_t i = 0, t = 0; i < cb.size(); ++i)
        for (int c = 0; c < blocks[cb[i]].tangent_size; ++c)
          dxi[t++] = xi[blocks[cb[i]].tangent_offset + c];
      SeedCoordinates(joint, c_old, dxi, cJ);
      joint.ChildFrame(rP, qP, cJ, rC, qC);
      const Vec3 r0 = old_frames[b][0].r_W;
      for (int i = 0; i < 3; ++i) start_shift[i] = (r_new[i] - r0[i]) - rC[i].v[0];
      for (int i = 0; i < 4; ++i) dq0[i] = qC[i].v[0];
    }
    // r'_n = r_n + dr_n + start_shift + sum_{j<=n} (c'_j - c_j - dc_j), c'_j the chord of
    // the same strain v at the new rotations, dc_j its first-order part.
    Vec3 acc = start_shift;
    // Node m's rotation at x and after the step, and its rate along the step (node 0: the
    // beam's start frame, above).
    struct NodeRotation {
      const double *q_old, *q_new;
      double dq[4];
    };
    double q0_old[4];
    QuatToArray(old_frames[b][0].q, q0_old);
    const size_t k0 = k;
    auto node_rotation = [&](int m, NodeRotation* r) {
      if (m == 0) {
        r->q_old = q0_old;
        r->q_new = q0_new;
        std::copy(dq0, dq0 + 4, r->dq);
        return;
      }
      const int oq = blocks[bl.QuaternionBlock(m)].offset;
      r->q_old = x.data() + oq;
      r->q_new = x_out->data() + oq;
      QuatRate(xi.data() + chords_[k0 + m - 1].omega, r->q_old, r->dq);
    };
    // Four elements at once in the lanes where their branches agree, else one.
    NodeRotation nodes[kLanes + 1];
    Vec3 chord[kLanes];
    ChordInputs in[kLanes];
    for (int n = 1; n <= bl.elements;) {
      const int width = n + kLanes - 1 <= bl.elements ? kLanes : 1;
      for (int m = 0; m <= width; ++m) node_rotation(n - 1 + m, &nodes[m]);
      for (int e = 0; e < width; ++e) {
        chord[e] = old_frames[b][n + e].r_W - old_frames[b][n + e - 1].r_W;
        in[e] = {nodes[e].q_old,     nodes[e].q_new,  nodes[e].dq,    nodes[e + 1].q_old,
                 nodes[e + 1].q_new, nodes[e + 1].dq, chord[e].data()};
      }
      // Where the lanes' branches differ (a series threshold between them), the four one by
      // one: a coarse helicoidal mesh can straddle a threshold in most groups.
      double delta[kLanes][3];
      if (width == 1 || !ChordIncrements4(kin, in, delta))
        for (int e = 0; e < width; ++e) ChordIncrement(kin, in[e], delta[e]);
      for (int e = 0; e < width; ++e, ++n) {
        for (int i = 0; i < 3; ++i) acc[i] += delta[e][i];
        const int o = blocks[bl.PositionBlock(n)].offset;
        x_out->segment<3>(o) = x.segment<3>(o) + xi.segment<3>(chords_[k0 + n - 1].position) + acc;
      }
    }
    k = k0 + bl.elements;
  }
}

void ChordRetraction::AddCurvature(const VecX& x, const VecX& g, SparseMatrix* H,
                                   double factor) const {
  if (g_model_breaks.retraction_curvature) return;  // a test's break (models/model_breaks.h)
  NodeFrames(problem_, x, &frames_);
  const std::vector<std::vector<NodeFrame>>& frames = frames_;
  if (H->rows() != pattern_rows_ || H->nonZeros() != pattern_nonzeros_)
    throw std::logic_error("ChordRetraction::AddCurvature: H is not on the constructor's pattern");
  double* values = H->valuePtr();
  const PatternView pattern(*H);
  // G_k: the position gradient carried by chord k, a suffix sum over the chain.
  Vec3 G = Vec3::Zero();
  for (size_t k = chords_.size(); k-- > 0;) {
    const Chord& c = chords_[k];
    G += g.segment<3>(c.position);
    const Vec3 chord = frames[c.beam][c.node].r_W - frames[c.beam][c.node - 1].r_W;
    // w = A (omega_prev, omega): A = [I/2 I/2], or [0 I] for the first chord of a beam, so
    // A^T M A is M / 4 in each of the chord's three node blocks, or M alone.
    NodeBlock nb[3];
    const int m = ChordBlocks(c.omega_prev, c.omega, nb);
    const double s = m == 3 ? 0.25 * factor : factor;
    const double gc = G.dot(chord);
    Sym3 M;  // s (sym(G c^T) - (G . c) I)
    for (int r = 0; r < 3; ++r)
      for (int e = 0; e <= r; ++e)
        M.a[r][e] = M.a[e][r] = s * (0.5 * (G[r] * chord[e] + chord[r] * G[e]) - (r == e ? gc : 0));
    if (c.runs) {  // the column runs found by the constructor
      for (int i = 0; i < m; ++i) {
        const bool diagonal = nb[i].row == nb[i].col;
        for (int col = 0; col < 3; ++col)
          AddRun(values + c.run[i][col], M, col, diagonal ? col : 0);
      }
    } else {
      for (int i = 0; i < m; ++i) AddBlock(pattern, values, nb[i], M);
    }
  }
}

}  // namespace jb
