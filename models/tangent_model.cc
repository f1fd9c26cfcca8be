// SPDX-License-Identifier: MIT
#include "models/tangent_model.h"

#include <ceres/jet.h>

#include <algorithm>
#include <stdexcept>

#include "models/element_gradient.h"
#include "models/element_hessian.h"

namespace jb {
namespace {

// The largest term reads r_N, q_N, the joint's coordinates, r_1, q_1.
constexpr int kMaxTermTangent = 12 + kMaxJointTangent;
constexpr int kElementTangent = 12;
static_assert(kMaxTermTangent <= kJetStride, "boundary terms use the joints' JetD");

// Tangent gradient of a term from the ambient values of its blocks (Term::blocks order), g in
// the local tangent coordinates. T = double or JetD (the joints' virtual overloads).
template <typename T>
T BoundaryGradient(const Problem& problem, const Term& term, T const* const* p, T* g) {
  const SupportModel& support = problem.support();
  if (term.kind == TermKind::kSupport && support.joint) {  // a joint whose parent is fixed
    T qP[4], coords[kMaxJointAmbient], g_unused[3];
    const double* q = support.q_ref.coeffs().data();  // x, y, z, w
    qP[0] = T(q[3]), qP[1] = T(q[0]), qP[2] = T(q[1]), qP[3] = T(q[2]);
    GatherCoordinates(*support.joint, p, coords);
    return support.joint->PotentialGradient(qP, coords, term.load, g_unused, g);
  }
  if (term.kind == TermKind::kSupport) {  // -M . u_0 phi_0
    const T m = T(term.load.M_W.dot(problem.support().u0_W));
    g[0] = -m;
    return -m * p[0][0];
  }
  if (term.kind == TermKind::kJoint) {
    const JointModel& j = problem.joint(term.joint);
    T qP[4], coords[kMaxJointAmbient];
    QuatNormalize(p[0], qP);
    GatherCoordinates(j, p + 1, coords);
    return j.PotentialGradient(qP, coords, term.load, g, g + 3);
  }
  T r0[3], q0[4], g12[kElementTangent];
  if (term.beam == 0 && support.joint) {  // node 0 is the ground joint's child frame
    const JointModel& j = *support.joint;
    const int nc = j.NumCoordinates(), nt = j.TangentSize();
    T coords[kMaxJointAmbient], g_unused[3];
    GatherCoordinates(j, p, coords);
    support.JointFrame(coords, r0, q0);
    const T e = ElementGradient(term.data, r0, q0, p[nc], p[nc + 1], g12);
    const double* q = support.q_ref.coeffs().data();
    const T qP[4] = {T(q[3]), T(q[0]), T(q[1]), T(q[2])};
    j.PullBack(qP, coords, g12, g12 + 3, g_unused, g);
    for (int i = 0; i < 6; ++i) g[nt + i] = g12[6 + i];
    return e;
  }
  if (term.beam == 0) {  // the support's frame: clamp (8), or pivot (9) omega_0 = u_0 dphi_0
    const SupportModel& s = problem.support();
    const bool pivot = s.type == SupportType::kPivot;
    s.Frame(pivot ? p[0] : nullptr, r0, q0);
    const int k = pivot ? 1 : 0;
    const T e = ElementGradient(term.data, r0, q0, p[k], p[k + 1], g12);
    if (pivot) {
      const T u[3] = {T(s.u0_W[0]), T(s.u0_W[1]), T(s.u0_W[2])};
      g[0] = Dot3(u, g12 + 3);
    }
    for (int i = 0; i < 6; ++i) g[k + i] = g12[6 + i];
    return e;
  }
  const JointModel& j = problem.joint(term.joint);  // the joint's child frame
  const int nc = j.NumCoordinates(), nt = j.TangentSize();
  T qP[4], coords[kMaxJointAmbient];
  QuatNormalize(p[1], qP);
  GatherCoordinates(j, p + 2, coords);
  j.ChildFrame(p[0], qP, coords, r0, q0);
  const T e = ElementGradient(term.data, r0, q0, p[2 + nc], p[3 + nc], g12);
  for (int i = 0; i < 3; ++i) g[i] = g12[i];
  j.PullBack(qP, coords, g12, g12 + 3, g + 3, g + 6);
  for (int i = 0; i < 6; ++i) g[6 + nt + i] = g12[6 + i];
  return e;
}

bool IsInterior(const Term& t) { return t.kind == TermKind::kElement && t.element > 0; }

// Values of the term's blocks at Retract(x, xi) with xi the jet's infinitesimal part: positions
// and scalars x + xi, quaternions exp(xi) q. `storage` holds them, `p` points per block.
template <typename J>
void SeedBlocks(const Problem& problem, const Term& term, const VecX& x, J* storage, const J** p) {
  int tangent = 0, ambient = 0;
  for (size_t k = 0; k < term.blocks.size(); ++k) {
    const Block& b = problem.blocks()[term.blocks[k]];
    J* v = storage + ambient;
    p[k] = v;
    if (b.kind == BlockKind::kQuaternion) {
      const J xi[3] = {J(0.0, tangent), J(0.0, tangent + 1), J(0.0, tangent + 2)};
      J e[4];
      const J q[4] = {J(x[b.offset]), J(x[b.offset + 1]), J(x[b.offset + 2]), J(x[b.offset + 3])};
      QuatExp(xi, e);
      QuatMul(e, q, v);
    } else {
      for (int i = 0; i < b.size; ++i) v[i] = J(x[b.offset + i], tangent + i);
    }
    tangent += b.tangent_size;
    ambient += b.size;
  }
}

// grad F(xi) = J_l(xi)^T G(xi) on the rotation blocks (header of tangent_model.h); the
// derivative part then holds Hess F(0), read into H (row-major, symmetrised).
template <typename J>
void ReadHessian(const Problem& problem, const Term& term, J* g, int K, double* g_out, double* H) {
  int tangent = 0;
  for (int blk : term.blocks) {
    const Block& b = problem.blocks()[blk];
    if (b.kind == BlockKind::kQuaternion) {
      const J xi[3] = {J(0.0, tangent), J(0.0, tangent + 1), J(0.0, tangent + 2)};
      J out[3];
      ApplyTransposeT(xi, g + tangent, out);
      for (int i = 0; i < 3; ++i) g[tangent + i] = out[i];
    }
    tangent += b.tangent_size;
  }
  for (int i = 0; i < K; ++i) {
    g_out[i] = g[i].a;
    for (int j = 0; j < K; ++j) H[i * K + j] = g[i].v[j];
  }
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < i; ++j) H[i * K + j] = H[j * K + i] = 0.5 * (H[i * K + j] + H[j * K + i]);
}

// An interior element (blocks r_0, q_0, r_1, q_1): models/element_hessian.h.
double InteriorHessian(const Problem& problem, const Term& term, const VecX& x, double* g_out,
                       double* H) {
  const auto& blocks = problem.blocks();
  const double* p[4];
  for (int k = 0; k < 4; ++k) p[k] = x.data() + blocks[term.blocks[k]].offset;
  return ElementHessian(term.data, p[0], p[1], p[2], p[3], g_out, H);
}

}  // namespace

int TermTangentSize(const Problem& problem, const Term& term) {
  int K = 0;
  for (int b : term.blocks) K += problem.blocks()[b].tangent_size;
  return K;
}

double TermGradient(const Problem& problem, const Term& term, const VecX& x, double* g) {
  const double* p[8];
  for (size_t k = 0; k < term.blocks.size(); ++k)
    p[k] = x.data() + problem.blocks()[term.blocks[k]].offset;
  if (IsInterior(term)) return ElementGradient(term.data, p[0], p[1], p[2], p[3], g);
  return BoundaryGradient(problem, term, p, g);
}

double TermHessian(const Problem& problem, const Term& term, const VecX& x, double* g, double* H) {
  const int K = TermTangentSize(problem, term);
  if (IsInterior(term)) return InteriorHessian(problem, term, x, g, H);
  if (K > kMaxTermTangent)
    throw std::logic_error("TermHessian: a term with more than 14 coordinates");
  JetD storage[kJetStride + 2], gj[kMaxTermTangent];
  const JetD* p[8];
  SeedBlocks(problem, term, x, storage, p);
  const JetD e = BoundaryGradient(problem, term, p, gj);
  ReadHessian(problem, term, gj, K, g, H);
  return e.a;
}

TangentModel::TangentModel(const Problem& problem) : problem_(problem) {
  const int n = problem.tangent_size();
  const auto& terms = problem.terms();
  index_begin_.reserve(terms.size() + 1);
  slot_begin_.reserve(terms.size() + 1);
  index_begin_.push_back(0);
  size_t local_size = 0;
  for (const Term& t : terms)
    for (int b : t.blocks) local_size += problem.blocks()[b].tangent_size;
  index_.reserve(local_size);
  for (const Term& t : terms) {
    for (int b : t.blocks) {
      const Block& blk = problem.blocks()[b];
      for (int k = 0; k < blk.tangent_size; ++k) index_.push_back(blk.tangent_offset + k);
    }
    index_begin_.push_back(static_cast<int>(index_.size()));
  }
  // The lower pattern column by column: the rows that share a term with column j, and j.
  std::vector<std::vector<int>> rows(n);
  for (int j = 0; j < n; ++j) rows[j].push_back(j);  // a full diagonal
  for (size_t t = 0; t < terms.size(); ++t)
    for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a)
      for (int c = index_begin_[t]; c < index_begin_[t + 1]; ++c)
        if (index_[a] > index_[c]) rows[index_[c]].push_back(index_[a]);
  pattern_.resize(n, n);
  std::vector<int> outer(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    std::sort(rows[j].begin(), rows[j].end());
    rows[j].erase(std::unique(rows[j].begin(), rows[j].end()), rows[j].end());
    outer[j + 1] = outer[j] + static_cast<int>(rows[j].size());
  }
  pattern_.reserve(outer[n]);
  pattern_.resizeNonZeros(outer[n]);
  std::copy(outer.begin(), outer.end(), pattern_.outerIndexPtr());
  for (int j = 0; j < n; ++j)
    std::copy(rows[j].begin(), rows[j].end(), pattern_.innerIndexPtr() + outer[j]);
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + outer[n], 0.0);
  // Slots only for the lower pairs (i >= j), in row-major order of (a, b): RawGradient walks
  // the pairs in the same order. Counted first, so the array is allocated once and exactly.
  size_t lower_pairs = 0;
  for (size_t t = 0; t < terms.size(); ++t)
    for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a)
      for (int c = index_begin_[t]; c < index_begin_[t + 1]; ++c)
        lower_pairs += index_[a] >= index_[c];
  slot_.reserve(lower_pairs);
  slot_begin_.push_back(0);
  for (size_t t = 0; t < terms.size(); ++t) {
    const int* index = index_.data() + index_begin_[t];
    const int K = index_begin_[t + 1] - index_begin_[t];
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) {
        const int i = index[a], j = index[b];
        if (i < j) continue;
        const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[j];
        const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[j + 1];
        slot_.push_back(
            static_cast<int>(std::lower_bound(begin, end, i) - pattern_.innerIndexPtr()));
      }
    slot_begin_.push_back(static_cast<int>(slot_.size()));
  }
  offset_ = RawGradient(problem.x_ref(), nullptr, nullptr);
  num_gradient_evaluations = 0;
}

double TangentModel::RawGradient(const VecX& x, VecX* g, SparseMatrix* H) const {
  const auto& terms = problem_.terms();
  if (g) g->setZero(problem_.tangent_size());
  if (H) {
    if (H->nonZeros() != pattern_.nonZeros() || H->rows() != pattern_.rows()) *H = pattern_;
    std::fill(H->valuePtr(), H->valuePtr() + H->nonZeros(), 0.0);
  }
  double e = 0, gt[kMaxTermTangent], Ht[kMaxTermTangent * kMaxTermTangent];
  for (size_t t = 0; t < terms.size(); ++t) {
    e += H ? TermHessian(problem_, terms[t], x, gt, Ht) : TermGradient(problem_, terms[t], x, gt);
    if (!g) continue;
    const int* index = index_.data() + index_begin_[t];
    const int K = index_begin_[t + 1] - index_begin_[t];
    for (int a = 0; a < K; ++a) (*g)[index[a]] += gt[a];
    if (!H) continue;
    double* values = H->valuePtr();
    const int* slot = slot_.data() + slot_begin_[t];
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b)
        if (index[a] >= index[b]) values[*slot++] += Ht[a * K + b];
  }
  return e;
}

double TangentModel::Gradient(const VecX& x, VecX* g) const {
  ++num_gradient_evaluations;
  return RawGradient(x, g, nullptr) - offset_;
}

double TangentModel::Assemble(const VecX& x, VecX* g, SparseMatrix* H) const {
  ++num_hessian_evaluations;
  return RawGradient(x, g, H) - offset_;
}

}  // namespace jb
