// SPDX-License-Identifier: MIT
#include "models/tangent_model.h"

#include <ceres/jet.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "models/element_gradient.h"
#include "models/element_hessian.h"
#include "models/lanes.h"
#include "models/terms.h"

namespace jb {
namespace {

constexpr int kElementTangent = 12;
// The largest term's ambient values: r_P, q_P, the joint's coordinates, r_1, q_1.
constexpr int kMaxTermAmbient = 7 + kMaxJointAmbient + 7;
static_assert(kMaxTermTangent <= kJetStride, "boundary terms use the joints' JetD");

// The first element of a beam (not interior): its node 0 is a map of the term's leading blocks,
// the support's frame (a clamp (8): none; a pivot (9): the angle phi_0) or a joint's child frame
// (a joint at the support: its coordinates; between beams: r_P, q_P and the coordinates). Its
// node 1 is the term's last two blocks. T = double or JetD.
template <typename T>
void NodeZeroFrame(const Problem& problem, const Term& term, T const* const* p, T* r0, T* q0) {
  const SupportModel& support = problem.support();
  if (term.beam == 0 && support.joint) {  // node 0 is the ground joint's child frame
    T coords[kMaxJointAmbient];
    GatherCoordinates(*support.joint, p, coords);
    support.JointFrame(coords, r0, q0);
  } else if (term.beam == 0) {
    support.Frame(support.type == SupportType::kPivot ? p[0] : nullptr, r0, q0);
  } else {
    const JointModel& j = problem.joint(term.joint);
    T qP[4], coords[kMaxJointAmbient];
    QuatNormalize(p[1], qP);
    GatherCoordinates(j, p + 2, coords);
    j.ChildFrame(p[0], qP, coords, r0, q0);
  }
}

// The transpose of NodeZeroFrame's tangent map: from the gradient (f, mu) with respect to node
// 0's (dr, omega) to the gradient with respect to the leading blocks' tangent coordinates, into
// g; returns their number.
template <typename T>
int PullBackNodeZero(const Problem& problem, const Term& term, T const* const* p, const T* f,
                     const T* mu, T* g) {
  const SupportModel& support = problem.support();
  if (term.beam == 0 && support.joint) {
    const JointModel& j = *support.joint;
    T coords[kMaxJointAmbient], qP[4], g_unused[3];
    GatherCoordinates(j, p, coords);
    const double* q = support.q_ref.coeffs().data();  // x, y, z, w
    qP[0] = T(q[3]), qP[1] = T(q[0]), qP[2] = T(q[1]), qP[3] = T(q[2]);
    j.PullBack(qP, coords, f, mu, g_unused, g);
    return j.TangentSize();
  }
  if (term.beam == 0) {
    if (support.type != SupportType::kPivot) return 0;
    const T u[3] = {T(support.u0_W[0]), T(support.u0_W[1]), T(support.u0_W[2])};
    g[0] = Dot3(u, mu);
    return 1;
  }
  const JointModel& j = problem.joint(term.joint);
  T qP[4], coords[kMaxJointAmbient];
  QuatNormalize(p[1], qP);
  GatherCoordinates(j, p + 2, coords);
  for (int i = 0; i < 3; ++i) g[i] = f[i];
  j.PullBack(qP, coords, f, mu, g + 3, g + 6);
  return 6 + j.TangentSize();
}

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
  const int last = static_cast<int>(term.blocks.size()) - 2;  // node 1: r_1, q_1
  NodeZeroFrame(problem, term, p, r0, q0);
  const T e = ElementGradient(term.data, r0, q0, p[last], p[last + 1], g12);
  const int m = PullBackNodeZero(problem, term, p, g12, g12 + 3, g);
  for (int i = 0; i < 6; ++i) g[m + i] = g12[6 + i];
  return e;
}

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

double ForwardHessian(const Problem& problem, const Term& term, const VecX& x, double* g,
                      double* H);

void CheckTermSize(int K) {
  if (K > kMaxTermTangent)
    throw std::logic_error("a term with " + std::to_string(K) + " tangent coordinates (at most " +
                           std::to_string(kMaxTermTangent) + ")");
}

// The first element of a beam: node 0 is NodeZeroFrame of the m leading coordinates, with
// tangent map M_0 (6 x m, row k = PullBackNodeZero of the unit vector e_k). With G the element's
// spatial gradient (closed form) and DG its first variation (ElementVariation),
//   Hess = sym(M^T DG M) + d/dxi [L(xi)^T (PullBackNodeZero(xi)[G_0], G_1)] at 0,
// M = diag(M_0, I_6), L the retraction's J_l^T on the quaternion blocks: the second term (the
// map's own second order, with G held) is one level of forward differentiation of the pull-back
// alone, not of the element.
double ChainedElementHessian(const Problem& problem, const Term& term, const VecX& x, double* g_out,
                             double* H) {
  const int K = TermTangentSize(problem, term), m = K - 6;
  const int last = static_cast<int>(term.blocks.size()) - 2;
  const double* p[8] = {};
  for (size_t k = 0; k < term.blocks.size(); ++k)
    p[k] = x.data() + problem.blocks()[term.blocks[k]].offset;
  double r0[3], q0[4], g12[kElementTangent], DG[kElementTangent * kElementTangent];
  NodeZeroFrame(problem, term, p, r0, q0);
  const double e = ElementVariation(term.data, r0, q0, p[last], p[last + 1], g12, DG);
  using MatK = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor,
                             kMaxTermTangent, kMaxTermTangent>;
  MatK M = MatK::Zero(kElementTangent, K);
  for (int k = 0; k < 6; ++k) {
    double unit[6] = {0, 0, 0, 0, 0, 0}, row[kMaxTermTangent];
    unit[k] = 1;
    PullBackNodeZero(problem, term, p, unit, unit + 3, row);
    for (int c = 0; c < m; ++c) M(k, c) = row[c];
  }
  for (int i = 0; i < 6; ++i) M(6 + i, m + i) = 1;
  // The pull-back at Retract(x, xi) with G held.
  JetD storage[kMaxTermAmbient], gj[kMaxTermTangent];
  const JetD* pj[8];
  SeedBlocks(problem, term, x, storage, pj);
  JetD f[3], mu[3];
  for (int i = 0; i < 3; ++i) f[i] = JetD(g12[i]), mu[i] = JetD(g12[3 + i]);
  PullBackNodeZero(problem, term, pj, f, mu, gj);
  for (int i = 0; i < 6; ++i) gj[m + i] = JetD(g12[6 + i]);
  ReadHessian(problem, term, gj, K, g_out, H);
  const Eigen::Map<const Eigen::Matrix<double, kElementTangent, kElementTangent, Eigen::RowMajor>>
      D(DG);
  const MatK MDM = M.transpose() * D * M;
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) H[i * K + j] += 0.5 * (MDM(i, j) + MDM(j, i));
  return e;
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
  if (IsInteriorElement(term)) return ElementGradient(term.data, p[0], p[1], p[2], p[3], g);
  return BoundaryGradient(problem, term, p, g);
}

double TermHessian(const Problem& problem, const Term& term, const VecX& x, double* g, double* H) {
  const int K = TermTangentSize(problem, term);
  if (IsInteriorElement(term)) return InteriorHessian(problem, term, x, g, H);
  CheckTermSize(K);
  if (term.kind == TermKind::kElement) return ChainedElementHessian(problem, term, x, g, H);
  return ForwardHessian(problem, term, x, g, H);
}

double TermHessianAD(const Problem& problem, const Term& term, const VecX& x, double* g,
                     double* H) {
  if (IsInteriorElement(term)) {
    const double* p[4];
    for (int k = 0; k < 4; ++k) p[k] = x.data() + problem.blocks()[term.blocks[k]].offset;
    return ElementHessianAD(term.data, p[0], p[1], p[2], p[3], g, H);
  }
  CheckTermSize(TermTangentSize(problem, term));
  return ForwardHessian(problem, term, x, g, H);
}

namespace {

// One level of forward differentiation of a term's analytic gradient (BoundaryGradient).
double ForwardHessian(const Problem& problem, const Term& term, const VecX& x, double* g,
                      double* H) {
  const int K = TermTangentSize(problem, term);
  JetD storage[kMaxTermAmbient], gj[kMaxTermTangent];
  const JetD* p[8];
  SeedBlocks(problem, term, x, storage, p);
  const JetD e = BoundaryGradient(problem, term, p, gj);
  ReadHessian(problem, term, gj, K, g, H);
  return e.a;
}

}  // namespace

TangentModel::TangentModel(const Problem& problem) : problem_(problem) {
  const int n = problem.tangent_size();
  const auto& terms = problem.terms();
  index_begin_.reserve(terms.size() + 1);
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
  // The lower pattern column by column: the rows that share a term with column j, and j. The
  // terms of each column first (compressed), then each column's rows from its terms, each row
  // once (stamp: the last column that took it), sorted; one array for all columns (a vector
  // per column was 1.9 ms of 2.7 for the measure's set-up at N = 1024).
  std::vector<int> terms_begin(n + 1, 0);
  for (size_t t = 0; t < terms.size(); ++t)
    for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a) ++terms_begin[index_[a] + 1];
  for (int j = 0; j < n; ++j) terms_begin[j + 1] += terms_begin[j];
  std::vector<int> terms_of(terms_begin[n]), fill(terms_begin.begin(), terms_begin.end() - 1);
  for (size_t t = 0; t < terms.size(); ++t)
    for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a)
      terms_of[fill[index_[a]]++] = static_cast<int>(t);
  std::vector<int>().swap(fill);
  // Column j's rows below the diagonal, each once, to f (stamp[i] == j: row i taken).
  std::vector<int> stamp(n, -1);
  auto for_rows = [&](int j, auto&& f) {
    for (int e = terms_begin[j]; e < terms_begin[j + 1]; ++e) {
      const int t = terms_of[e];
      for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a) {
        const int i = index_[a];
        if (i > j && stamp[i] != j) {
          stamp[i] = j;
          f(i);
        }
      }
    }
  };
  std::vector<int> outer(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    int count = 1;  // a full diagonal
    for_rows(j, [&](int) { ++count; });
    outer[j + 1] = outer[j] + count;
  }
  std::fill(stamp.begin(), stamp.end(), -1);
  std::vector<int> inner(outer[n]);  // exactly the pattern's size
  for (int j = 0; j < n; ++j) {
    int* rows = inner.data() + outer[j];
    int k = 0;
    rows[k++] = j;
    for_rows(j, [&](int i) { rows[k++] = i; });
    std::sort(rows, rows + k);
  }
  pattern_ = SparsityPattern(std::move(outer), std::move(inner));
  // The terms whose local coordinates are consecutive tangent indices (an interior element's
  // r_n, omega_n, r_n+1, omega_n+1) and whose columns hold consecutive rows of the pattern, for
  // the scatter's contiguous path (the lanes' path: an interior element has 12 coordinates).
  consecutive_term_.assign(terms.size(), 1);
  const PatternView view(pattern_);
  for (size_t t = 0; t < terms.size(); ++t)
    for (int a = index_begin_[t]; a < index_begin_[t + 1]; ++a)
      if ((a > index_begin_[t] && index_[a] != index_[a - 1] + 1) ||
          !ColumnSlots(view, index_[a]).consecutive)
        consecutive_term_[t] = 0;
  offset_ = RawGradient(problem.x_ref(), nullptr, nullptr);
  potential_offset_ = ChainPotential(problem, problem.x_ref());
  num_gradient_evaluations = 0;
}

double TangentModel::RawGradient(const VecX& x, VecX* g, SparseMatrix* H) const {
  const auto& terms = problem_.terms();
  if (g) g->setZero(problem_.tangent_size());
  if (H) {
    if (H->nonZeros() != pattern_.nonZeros() || H->rows() != pattern_.rows())
      SetZeroMatrixOn(pattern_, H);
    std::fill(H->valuePtr(), H->valuePtr() + H->nonZeros(), 0.0);
  }
  const PatternView pattern(pattern_);
  double e = 0, g1[kMaxTermTangent], H1[kMaxTermTangent * kMaxTermTangent];
  Lanes e4, g4[12], H4[144];  // four interior elements' (ElementHessianLanes)
  for (size_t t = 0; t < terms.size();) {
    // Four interior elements at once where they can share the lanes and each of their columns
    // is one run of the pattern (consecutive_term_: ScatterLane).
    FourElements f;
    if (H && GatherFourElements(problem_, x, t, &f) && consecutive_term_[t] &&
        consecutive_term_[t + 1] && consecutive_term_[t + 2] && consecutive_term_[t + 3]) {
      if (ElementHessianLanes(f.d, f.r0, f.q0, f.r1, f.q1, &e4, g4, H4)) {
        for (int k = 0; k < kLanes; ++k) e += e4.v[k];
        if (g) {
          ScatterLane<0>(pattern, t, g4, H4, g, H);
          ScatterLane<1>(pattern, t + 1, g4, H4, g, H);
          ScatterLane<2>(pattern, t + 2, g4, H4, g, H);
          ScatterLane<3>(pattern, t + 3, g4, H4, g, H);
        }
        t += kLanes;
        continue;
      }
    }
    e += H ? TermHessian(problem_, terms[t], x, g1, H1) : TermGradient(problem_, terms[t], x, g1);
    if (g) Scatter(pattern, t, g1, H ? H1 : nullptr, g, H);
    ++t;
  }
  return e;
}

// Adds interior element t's gradient and Hessian, lane L of the four-lane output, into g and H,
// for an element of consecutive columns (consecutive_term_; RawGradient takes the lanes only
// for four such elements): each column b's rows b .. 11 are one run of its values; the entries are
// read from the lane in place, with fixed trip counts. The same additions, in the same order, as
// Scatter of the lane's transposed copy.
template <int L>
void TangentModel::ScatterLane(const PatternView& pattern, size_t t, const Lanes* g4,
                               const Lanes* H4, VecX* g, SparseMatrix* H) const {
  constexpr int K = 12;  // an interior element's tangent size (Problem::lane_group)
  const int j0 = index_[index_begin_[t]];
  double* gv = g->data() + j0;
  for (int a = 0; a < K; ++a) gv[a] += g4[a].v[L];
  double* values = H->valuePtr();
  // Column j's first slot is (j, j): the pattern has a full diagonal and sorted rows.
  const int* begin = pattern.outer + j0;
#pragma GCC unroll 12
  for (int b = 0; b < K; ++b) {
    double* v = values + begin[b];
    const Lanes* h = H4 + b * K;  // row b = column b (H symmetric)
#pragma GCC unroll 12
    for (int a = b; a < K; ++a) v[a - b] += h[a].v[L];
  }
}

// Adds term t's local gradient gt (and Hessian Ht, row-major, unless null) into g and H.
void TangentModel::Scatter(const PatternView& pattern, size_t t, const double* gt, const double* Ht,
                           VecX* g, SparseMatrix* H) const {
  const int* index = index_.data() + index_begin_[t];
  const int K = index_begin_[t + 1] - index_begin_[t];
  for (int a = 0; a < K; ++a) (*g)[index[a]] += gt[a];
  if (!Ht) return;
  double* values = H->valuePtr();
  const bool consecutive = consecutive_term_[t];
  for (int b = 0; b < K; ++b) {  // column by column: each column's range is read once
    // The term's pairs are on the pattern by construction.
    const int j = index[b];
    const ColumnSlots slot(pattern, j);
    if (consecutive) {
      // Rows j .. index[K - 1], consecutive in the column: its slots from j's on; Ht's row b
      // (= its column b: Ht is symmetric) from the diagonal on.
      double* v = values + slot(j);
      const double* h = Ht + b * K;
      for (int a = b; a < K; ++a) v[a - b] += h[a];
      continue;
    }
    for (int a = 0; a < K; ++a)
      if (index[a] >= j) values[slot(index[a])] += Ht[a * K + b];
  }
}

double TangentModel::Energy(const VecX& x) const {
  ++num_energy_evaluations;
  return ChainPotential(problem_, x) - potential_offset_;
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
