// SPDX-License-Identifier: MIT
#include "solvers/gradient_flow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "models/energy_model.h"
#include "solvers/convergence.h"
#include "solvers/implicit_flow.h"
#include "solvers/residual.h"

namespace jb {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// ---------------------------------------------------------------------------------------------
// The metric.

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

SparseMatrix FlowMetricWorkspace::Matrix(const SparseMatrix& pattern) const {
  if (metric_ == FlowMetric::kStiffness) return stiffness_;
  SparseMatrix G = pattern;
  G.coeffs().setZero();
  auto add = [&](int i, int j, double v) {  // G(i, j) += v, lower triangle
    if (i < j) std::swap(i, j);
    const int* begin = G.innerIndexPtr() + G.outerIndexPtr()[j];
    const int* end = G.innerIndexPtr() + G.outerIndexPtr()[j + 1];
    const int* it = std::lower_bound(begin, end, i);
    if (it == end || *it != i) throw std::logic_error("flow metric entry outside the tangent pattern");
    G.valuePtr()[it - G.innerIndexPtr()] += v;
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
  auto add = [&](int block, int first_node, int joint, int index, double length) {
    Coordinate c;
    c.block = block;
    c.tangent = blocks[block].tangent_offset;
    c.first_node = first_node;
    c.joint = joint;
    c.index = index;
    c.weight = blocks[block].kind == BlockKind::kAngle ? 2.0 * length / L : length / (L * L * L);
    coordinates_.push_back(c);
  };
  const SupportModel& s = problem_.support();
  if (s.block >= 0) {
    add(s.block, 0, -1, 0, l_down[0]);
    // q_0 = Rot_W(u_0, phi_0) q_ref; the l2 metric has J = I.
    if (metric_ == FlowMetric::kH1) coordinates_.back().T.tail<3>() = s.u0_W;
  }
  for (int j = 0; j < problem_.num_joints(); ++j) {
    const auto& cb = problem_.joint_layout(j).coord_blocks;
    for (size_t i = 0; i < cb.size(); ++i)
      add(cb[i], first[j + 1], j, static_cast<int>(i), l_down[j + 1]);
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
  const BeamLayout& parent = problem_.beams()[c->joint];
  const double* r = x.data() + blocks[parent.PositionBlock(parent.elements)].offset;
  const double* q = x.data() + blocks[parent.QuaternionBlock(parent.elements)].offset;
  double qn[4];
  QuatNormalize(q, qn);
  JetD r_P[3], q_P[4], coords[2], r_C[3], q_C[4];
  for (int i = 0; i < 3; ++i) r_P[i] = JetD(r[i]);
  for (int i = 0; i < 4; ++i) q_P[i] = JetD(qn[i]);
  const auto& cb = problem_.joint_layout(c->joint).coord_blocks;
  for (size_t i = 0; i < cb.size(); ++i) coords[i] = JetD(x[blocks[cb[i]].offset]);
  coords[c->index].v[0] = 1.0;
  problem_.joint(c->joint).ChildFrame(r_P, q_P, coords, r_C, q_C);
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
    if (metric_ == FlowMetric::kH1 && c.joint >= 0) ChildFrameTangent(x, &c);  // l2: J = I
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

namespace {

constexpr double kArmijo = 1e-4;    // c1
constexpr double kGrow = 2.0;       // tau after an accepted step
constexpr double kShrink = 0.25;    // tau after a rejected step
constexpr double kFirstStep = 0.1;  // metric length of the first trial step
constexpr double kMaxStep = 1.0;    // metric length cap of any trial step
constexpr double kEps = std::numeric_limits<double>::epsilon();
// Two evaluations of J_0 differ by a few eps max(|J_0|, F_s L) of rounding (measured: 3e-16 rms
// at |J_0| ~ 1). Below kRoundingRegime eps of predicted change <dJ_0, xi> the energy difference
// is taken from the gradients instead (the trapezoidal rule, error O(|xi|^3)).
constexpr double kRoundingRegime = 1024;

// Everything an iteration touches, sized once per problem.
struct FlowWorkspace {
  FlowWorkspace(const Problem& p, FlowMetric m)
      : metric(p, m),
        coordinate_blocks(metric.coordinate_blocks()),
        held(coordinate_blocks.size(), false) {
    const int n = p.tangent_size();
    for (VecX* v : {&g, &g_prev, &g_trial, &pg, &z, &xi_rel, &xi, &y, &gs}) v->setZero(n);
    x_new.setZero(p.num_parameters());
  }
  FlowMetricWorkspace metric;
  std::vector<int> coordinate_blocks;
  std::vector<bool> held;
  VecX g, g_prev, g_trial, pg, z, xi_rel, xi, y, gs, x_new;
};

// Slides at a stop pushed outward by the gradient are held (the KKT rule of the residual).
void HoldSlides(const Problem& problem, const VecX& x, FlowWorkspace* ws) {
  ws->pg = ws->g;
  for (size_t i = 0; i < ws->coordinate_blocks.size(); ++i) {
    const Block& b = problem.blocks()[ws->coordinate_blocks[i]];
    const double v = x[b.offset], gi = ws->g[b.tangent_offset];
    ws->held[i] = AtBound(b, v) && ((v > 0 && gi < 0) || (v < 0 && gi > 0));
    if (ws->held[i]) ws->pg[b.tangent_offset] = 0;
  }
}

// The search direction -G^{-1} P dJ_0, kept as z in the relative coordinates of the metric;
// returns <P dJ_0, G^{-1} P dJ_0>.
double Direction(const Problem& problem, const VecX& x, FlowWorkspace* ws) {
  HoldSlides(problem, x, ws);
  ws->metric.SetPoint(x, ws->held);
  ws->metric.RelativeInverse(ws->pg, &ws->z);
  ws->metric.FromRelative(ws->z, &ws->xi);
  return ws->pg.dot(ws->xi);
}

// The trial point x_new = P(Retract(x, xi)) for the step tau along -z. Slides are clamped to
// their stops in the relative coordinates, so that the chain downstream follows the slide
// actually taken. Returns the largest step component (positions and slides in L).
double TrialPoint(const Problem& problem, const VecX& x, double tau, FlowWorkspace* ws) {
  ws->xi_rel = -tau * ws->z;
  for (int blk : ws->coordinate_blocks) {
    const Block& b = problem.blocks()[blk];
    if (b.kind != BlockKind::kSlide) continue;
    const double v = x[b.offset];
    double& d = ws->xi_rel[b.tangent_offset];
    d = std::clamp(v + d, b.lower, b.upper) - v;
  }
  ws->metric.FromRelative(ws->xi_rel, &ws->xi);
  Retract(problem, x, ws->xi, &ws->x_new);
  const double L = problem.length_scale();
  double step = 0;
  for (const Block& b : problem.blocks()) {
    const double scale = (b.kind == BlockKind::kPosition || b.kind == BlockKind::kSlide) ? L : 1;
    for (int i = 0; i < b.tangent_size; ++i)
      step = std::max(step, std::abs(ws->xi[b.tangent_offset + i]) / scale);
    if (b.kind == BlockKind::kSlide)
      ws->x_new[b.offset] = std::clamp(ws->x_new[b.offset], b.lower, b.upper);
  }
  return step;
}

struct StepResult {
  bool accepted = false;
  double energy = 0;          // J_0 at the accepted point (see Backtrack)
  bool has_gradient = false;  // ws->g_trial holds dJ_0 there
};

// Backtracking from *tau until the energy decreases enough (projected Armijo on the step xi
// actually taken, J_0(x_new) - J_0(x) <= c1 <dJ_0, xi>). Where |<dJ_0, xi>| is below
// kRoundingRegime eps max(|J_0|, F_s L), the direct difference of two energies is mostly noise
// and a "strict decrease" test on it stalls at residuals ~1e-6 (measured); there the difference is
// the trapezoidal rule 1/2 <dJ_0(x) + dJ_0(x_new), xi> along the retraction (xi is the constant
// velocity of t -> Retract(x, t xi) in tangent coordinates), the approximate Armijo condition of
// Hager and Zhang (CG_DESCENT), and the energy of x_new is continued as J_0(x) plus that
// difference.
StepResult Backtrack(const Problem& problem, const EnergyModel& energy, const VecX& x, double e,
                     double* tau, FlowWorkspace* ws) {
  const double rounding = kRoundingRegime * kEps *
                          std::max(std::abs(e), problem.force_scale() * problem.length_scale());
  for (;;) {
    const double step = TrialPoint(problem, x, *tau, ws);
    const double slope = ws->g.dot(ws->xi);
    const double model = kArmijo * std::min(slope, 0.0);
    if (-slope > rounding) {
      const double e_new = energy.Energy(ws->x_new);
      if (std::isfinite(e_new) && e_new <= e + model) return {true, e_new, false};
    } else {
      energy.Gradient(ws->x_new, &ws->g_trial);
      const double de = 0.5 * (slope + ws->g_trial.dot(ws->xi));
      if (std::isfinite(de) && de < 0 && de <= model) return {true, e + de, true};
    }
    if (!(step >= 4 * kEps)) return {};  // the step no longer changes x (also NaN)
    *tau *= kShrink;
  }
}

// Barzilai-Borwein step for the step s just taken, y = g - g_prev, in the metric of its start
// point: alternately BB1 = <s, G s> / <s, y> (long) and BB2 = <s, y> / <y, G^{-1} y> (short),
// the alternating BB of Dai and Fletcher; 0 when the curvature along s is not positive.
double BarzilaiBorwein(int iteration, const VecX& s, const VecX& g, const VecX& g_prev,
                       FlowWorkspace* ws) {
  const double sy = s.dot(g) - s.dot(g_prev);
  if (!(sy > 0)) return 0;
  if (iteration % 2 == 1) {
    ws->metric.Apply(s, &ws->gs);
    return s.dot(ws->gs) / sy;
  }
  ws->y = g - g_prev;
  ws->metric.ApplyInverse(ws->y, &ws->gs);
  return sy / ws->y.dot(ws->gs);
}

struct FlowTrace {
  const SolverOptions& options;
  const GradientFlowSettings& settings;
  Report* report;
  void Record(int iteration, const VecX& x, double energy, double residual) const {
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(residual);
      report->energy_trajectory.push_back(energy);
    }
    if (settings.observer) settings.observer(iteration, x);
    if (options.verbose)
      std::cerr << "  iteration " << iteration << "  energy " << energy << "  residual " << residual
                << "\n";
  }
};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void GradientFlowSolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                                 Report* report) const {
  FlowMetric metric = metric_;
  if (options.metric == "stiffness") {
    if (metric_ != FlowMetric::kH1) {
      report->status = SolverStatus::kInvalidInput;
      report->message = "the stiffness metric is an option of gradient-flow-h1";
      return;
    }
    metric = FlowMetric::kStiffness;
  }
  if (options.integrator == "implicit") {
    const FlowMetricWorkspace workspace(problem, metric);
    RunImplicitFlow(problem, workspace.Matrix(TangentModel(problem).pattern()),
                    options, settings_.observer, x, report);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  EnergyModel energy(problem);
  FlowWorkspace ws(problem, metric);
  const FlowTrace trace{options, settings_, report};
  if (options.record_trajectory) {
    const size_t n = static_cast<size_t>(std::min(options.max_iterations, 1 << 16)) + 1;
    report->residual_trajectory.reserve(n);
    report->energy_trajectory.reserve(n);
  }
  for (const Block& b : problem.blocks())  // start inside the stops
    if (b.kind == BlockKind::kSlide) (*x)[b.offset] = std::clamp((*x)[b.offset], b.lower, b.upper);

  energy.Gradient(*x, &ws.g);
  double e = energy.Energy(*x);
  // The convergence measure (solvers/convergence.h) costs about one tangent assembly and
  // factorisation, tens of gradients: it is taken every kMeasureEvery steps (every step when a
  // trajectory is recorded), and when the energy cannot be decreased any more.
  constexpr int kMeasureEvery = 100;
  const ConvergenceMeasure measure(problem);
  double residual = measure.Measure(*x).residual;
  trace.Record(0, *x, e, residual);
  double tau = 0, tau_bb = 0;
  int iteration = 0;
  report->status = SolverStatus::kConverged;
  while (residual > options.tolerance) {
    if (CapReached(options, iteration, Seconds(start), report)) break;
    const double gd = Direction(problem, *x, &ws);
    if (!(gd > 0) || !std::isfinite(gd)) {
      report->status = SolverStatus::kFailed;
      report->message = "the gradient is not finite";
      break;
    }
    // Trial step: the metric scale first, then BB (or the doubled step), capped.
    if (tau == 0)
      tau = kFirstStep / std::sqrt(gd);
    else
      tau = settings_.barzilai_borwein && tau_bb > 0 ? tau_bb : kGrow * tau;
    tau = std::min(tau, kMaxStep / std::sqrt(gd));
    const StepResult step = Backtrack(problem, energy, *x, e, &tau, &ws);
    if (!step.accepted && (residual = measure.Measure(*x).residual) <= options.tolerance) break;
    if (!step.accepted) {
      std::ostringstream os;
      os << "the energy cannot be decreased further at double precision (step underflow at "
            "residual "
         << residual << ")";
      report->status = SolverStatus::kFailed;
      report->message = os.str();
      break;
    }
    ++iteration;
    x->swap(ws.x_new);
    e = step.energy;
    std::swap(ws.g, ws.g_prev);
    if (step.has_gradient)
      std::swap(ws.g, ws.g_trial);
    else
      energy.Gradient(*x, &ws.g);
    tau_bb = BarzilaiBorwein(iteration, ws.xi, ws.g, ws.g_prev, &ws);
    if (options.record_trajectory || iteration % kMeasureEvery == 0) {
      residual = measure.Measure(*x).residual;
      trace.Record(iteration, *x, e, residual);
    } else if (settings_.observer) {
      settings_.observer(iteration, *x);
    }
  }
  report->iterations = iteration;
  report->energy_evaluations += energy.num_energy_evaluations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
}

}  // namespace jb
