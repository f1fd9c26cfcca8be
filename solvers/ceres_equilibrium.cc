// SPDX-License-Identifier: MIT
#include "solvers/ceres_equilibrium.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <ceres/ceres.h>

#include "models/energy_model.h"
#include "solvers/ceres_common.h"
#include "solvers/residual.h"

namespace jb {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using TermHessianMatrix = Eigen::Matrix<double, kJetStride, kJetStride>;
// The largest term reads r_N, q_N, phi, delta, r_1, q_1: 16 ambient coordinates = kJetStride.
constexpr int kMaxTermBlocks = 6;

// The potential of one term, its blocks in the order of models/problem.h (Term), templated on
// the scalar: the composition of the mechanics of models/terms.cc (InteriorElement,
// BoundaryTerm), which keeps its functors private; the formulas are models/element.h and the
// JointModel's.
template <typename T>
T TermPotential(const Problem& problem, const Term& term, T const* const* p) {
  if (term.kind == TermKind::kSupport)  // -M . u_0 phi_0: the moment's work through (9)
    return -T(term.load.M_W.dot(problem.support().u0_W)) * p[0][0];
  if (term.kind == TermKind::kJoint) {
    const JointModel& j = problem.joint(term.joint);
    T qP[4], coords[2] = {T(0), T(0)};
    QuatNormalize(p[0], qP);
    for (int i = 0; i < j.NumCoordinates(); ++i) coords[i] = p[1 + i][0];
    return j.Potential(qP, coords, term.load);
  }
  if (term.element > 0) return ElementPotential(term.data, p[0], p[1], p[2], p[3]);
  T r0[3], q0[4];  // the element's start frame: the support's or the joint's child frame
  int next = 0;
  if (term.beam == 0) {
    const SupportModel& s = problem.support();
    const T* phi = s.type == SupportType::kPivot ? p[next++] : nullptr;
    s.Frame(phi, r0, q0);
  } else {
    const JointModel& j = problem.joint(term.joint);
    T qP[4], coords[2] = {T(0), T(0)};
    QuatNormalize(p[1], qP);
    for (int i = 0; i < j.NumCoordinates(); ++i) coords[i] = p[2 + i][0];
    j.ChildFrame(p[0], qP, coords, r0, q0);
    next = 2 + j.NumCoordinates();
  }
  return ElementPotential(term.data, r0, q0, p[next], p[next + 1]);
}

// The ambient coordinates of term t at x, packed: values[0..n), and where each block starts.
int PackTerm(const Problem& problem, const Term& term, const VecX& x, double* values,
             int* offsets) {
  int n = 0;
  if (term.blocks.size() > kMaxTermBlocks)
    throw std::logic_error("ceres-equilibrium: a term reads more than 6 blocks");
  for (size_t i = 0; i < term.blocks.size(); ++i) {
    const Block& b = problem.blocks()[term.blocks[i]];
    offsets[i] = n;
    if (n + b.size > kJetStride)
      throw std::logic_error("ceres-equilibrium: a term reads more than 16 coordinates");
    for (int k = 0; k < b.size; ++k) values[n++] = x[b.offset + k];
  }
  return n;
}

// Ambient gradient g[0..n) of the term (first-order jets).
void TermGradient(const Problem& problem, const Term& term, const double* values,
                  const int* offsets, int n, double* g) {
  JetD v[kJetStride];
  const JetD* p[kMaxTermBlocks];
  for (int i = 0; i < n; ++i) v[i] = JetD(values[i], i);
  for (size_t k = 0; k < term.blocks.size(); ++k) p[k] = v + offsets[k];
  const JetD e = TermPotential(problem, term, p);
  for (int i = 0; i < n; ++i) g[i] = e.v[i];
}

// Ambient gradient and Hessian of the term (forward over forward, models/nested_jet.h).
void TermHessian(const Problem& problem, const Term& term, const double* values,
                 const int* offsets, int n, double* g, TermHessianMatrix* H) {
  JetJetD v[kJetStride];
  const JetJetD* p[kMaxTermBlocks];
  for (int i = 0; i < n; ++i) {
    v[i].a = JetD(values[i], i);
    v[i].v[i] = JetD(1.0);
  }
  for (size_t k = 0; k < term.blocks.size(); ++k) p[k] = v + offsets[k];
  const JetJetD e = TermPotential(problem, term, p);
  for (int i = 0; i < n; ++i) {
    g[i] = e.a.v[i];
    for (int j = 0; j < n; ++j) (*H)(i, j) = e.v[i].v[j];
  }
}

// The assembled system: per unknown block b, its row R_b and the ambient Jacobian blocks
// dR_b/dx_c for the blocks c it reads (header comment of solvers/ceres_equilibrium.h).
class System {
 public:
  explicit System(const Problem& problem);
  void Assemble(const VecX& x, bool with_jacobian);
  bool has_jacobian() const { return has_jacobian_; }
  // Whether the rows must be assembled again at the same point (a slide held or released).
  bool stale() const { return stale_; }
  const std::vector<int>& reads(int b) const { return rows_[b].reads; }
  const VecX& residual(int b) const { return rows_[b].r; }
  const RowMatrix& jacobian(int b, int k) const { return rows_[b].J[k]; }
  void set_held(int b, bool held) {
    stale_ = stale_ || rows_[b].held != held;
    rows_[b].held = held;
  }
  bool held(int b) const { return rows_[b].held; }
  long residual_assemblies = 0, jacobian_assemblies = 0;

 private:
  struct Row {
    std::vector<int> reads;     // blocks sharing a term with this one, itself included
    int self = 0;               // index of the block itself in `reads`
    double scale = 1;           // 1 / s_b
    bool held = false;
    VecX r;                     // tangent rows
    std::vector<RowMatrix> J;   // tangent rows x ambient columns, per block read
    Eigen::Vector4d ambient_g;  // quaternion blocks: the ambient gradient (d P^T / dq term)
  };
  int Slot(int b, int c) const;
  void AddTerm(int t, const VecX& x, bool with_jacobian);
  void FinishRows(bool with_jacobian);

  const Problem& problem_;
  std::vector<Row> rows_;
  std::vector<std::vector<int>> slots_;  // per term: slots_[t][i * size + j], Row::J index
  bool has_jacobian_ = false, stale_ = true;
};

System::System(const Problem& problem) : problem_(problem), rows_(problem.blocks().size()) {
  const auto& blocks = problem.blocks();
  for (size_t b = 0; b < blocks.size(); ++b) rows_[b].reads = {static_cast<int>(b)};
  for (const Term& t : problem.terms())
    for (int b : t.blocks)
      for (int c : t.blocks)
        if (Slot(b, c) < 0) rows_[b].reads.push_back(c);
  for (size_t b = 0; b < blocks.size(); ++b) {
    Row& row = rows_[b];
    std::sort(row.reads.begin(), row.reads.end());
    row.self = Slot(static_cast<int>(b), static_cast<int>(b));
    const bool moment = blocks[b].kind == BlockKind::kQuaternion ||
                        blocks[b].kind == BlockKind::kAngle;
    row.scale = 1.0 / (problem.force_scale() * (moment ? problem.length_scale() : 1.0));
    row.r.setZero(blocks[b].tangent_size);
    for (int c : row.reads)
      row.J.push_back(RowMatrix::Zero(blocks[b].tangent_size, blocks[c].size));
  }
  for (const Term& t : problem.terms()) {
    const int m = static_cast<int>(t.blocks.size());
    std::vector<int> s(m * m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) s[i * m + j] = Slot(t.blocks[i], t.blocks[j]);
    slots_.push_back(s);
  }
}

int System::Slot(int b, int c) const {
  const auto& r = rows_[b].reads;
  const auto it = std::find(r.begin(), r.end(), c);
  return it == r.end() ? -1 : static_cast<int>(it - r.begin());
}

void System::Assemble(const VecX& x, bool with_jacobian) {
  for (Row& row : rows_) {
    row.r.setZero();
    row.ambient_g.setZero();
    if (with_jacobian)
      for (RowMatrix& J : row.J) J.setZero();
  }
  for (size_t t = 0; t < problem_.terms().size(); ++t)
    AddTerm(static_cast<int>(t), x, with_jacobian);
  FinishRows(with_jacobian);
  has_jacobian_ = with_jacobian;
  stale_ = false;
  ++(with_jacobian ? jacobian_assemblies : residual_assemblies);
}

// Scatters the term's tangent gradient rows P^T g (or g) and their Jacobian P^T H (or H).
void System::AddTerm(int t, const VecX& x, bool with_jacobian) {
  const Term& term = problem_.terms()[t];
  double values[kJetStride], g[kJetStride];
  int offsets[kMaxTermBlocks];
  TermHessianMatrix H;
  const int n = PackTerm(problem_, term, x, values, offsets);
  if (with_jacobian)
    TermHessian(problem_, term, values, offsets, n, g, &H);
  else
    TermGradient(problem_, term, values, offsets, n, g);
  const int m = static_cast<int>(term.blocks.size());
  for (int i = 0; i < m; ++i) {
    const Block& bi = problem_.blocks()[term.blocks[i]];
    Row& row = rows_[term.blocks[i]];
    const Eigen::Map<const VecX> gi(g + offsets[i], bi.size);
    Eigen::MatrixXd T = Eigen::MatrixXd::Identity(bi.size, bi.size);  // rows: tangent of ambient
    if (bi.kind == BlockKind::kQuaternion) {
      T = QuaternionTangentMap(x.data() + bi.offset).transpose();
      row.ambient_g += gi;
    }
    row.r += T * gi;
    if (!with_jacobian) continue;
    for (int j = 0; j < m; ++j) {
      const int size_j = problem_.blocks()[term.blocks[j]].size;
      row.J[slots_[t][i * m + j]] += T * H.block(offsets[i], offsets[j], bi.size, size_j);
    }
  }
}

// The d P^T / dq columns of the quaternion rows, the scales, and the rows of held slides.
void System::FinishRows(bool with_jacobian) {
  const auto& blocks = problem_.blocks();
  for (size_t b = 0; b < rows_.size(); ++b) {
    Row& row = rows_[b];
    if (with_jacobian && blocks[b].kind == BlockKind::kQuaternion) {
      for (int k = 0; k < 4; ++k) {
        double e[4] = {0, 0, 0, 0};
        e[k] = 1;
        row.J[row.self].col(k) += QuaternionTangentMap(e).transpose() * row.ambient_g;
      }
    }
    const double s = row.held ? 0.0 : row.scale;
    row.r *= s;
    if (with_jacobian)
      for (RowMatrix& J : row.J) J *= s;
  }
}

// Residual block of unknown block b: copies its rows from the assembled system.
class RowCost : public ceres::CostFunction {
 public:
  RowCost(const Problem& problem, const System* system, int b) : system_(system), b_(b) {
    set_num_residuals(problem.blocks()[b].tangent_size);
    for (int c : system->reads(b))
      mutable_parameter_block_sizes()->push_back(problem.blocks()[c].size);
  }
  bool Evaluate(double const* const* /*parameters: assembled from *x*/, double* residuals,
                double** jacobians) const override {
    if (system_->stale() || (jacobians != nullptr && !system_->has_jacobian())) return false;
    Eigen::Map<VecX>(residuals, num_residuals()) = system_->residual(b_);
    if (jacobians == nullptr) return true;
    for (size_t k = 0; k < system_->reads(b_).size(); ++k) {
      if (jacobians[k] == nullptr) continue;
      const RowMatrix& J = system_->jacobian(b_, static_cast<int>(k));
      Eigen::Map<RowMatrix>(jacobians[k], J.rows(), J.cols()) = J;
    }
    return true;
  }

 private:
  const System* system_;
  int b_;
};

// Assembles the system once per evaluation point (Ceres has written the point into *x).
class AssembleAtEvaluationPoint : public ceres::EvaluationCallback {
 public:
  AssembleAtEvaluationPoint(System* system, const VecX* x) : system_(system), x_(x) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    if (new_evaluation_point || system_->stale() ||
        (evaluate_jacobians && !system_->has_jacobian()))
      system_->Assemble(*x_, evaluate_jacobians);
  }

 private:
  System* system_;
  const VecX* x_;
};

}  // namespace

struct EquilibriumCeresProblem::Impl {
  Impl(const Problem& p, VecX* x) : problem(p), x(x), system(p), assemble(&system, x) {}
  ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.evaluation_callback = &assemble;
    return o;
  }

  const Problem& problem;
  VecX* x;
  System system;
  AssembleAtEvaluationPoint assemble;
  ceres::QuaternionManifold quaternion;
  std::vector<std::unique_ptr<RowCost>> costs;
  std::unique_ptr<ceres::Problem> cp;
};

EquilibriumCeresProblem::EquilibriumCeresProblem(const Problem& problem, VecX* x)
    : impl_(std::make_unique<Impl>(problem, x)) {
  impl_->cp = std::make_unique<ceres::Problem>(impl_->Options());
  AddParameterBlocks(problem, x, &impl_->quaternion, impl_->cp.get());
  for (size_t b = 0; b < problem.blocks().size(); ++b) {
    impl_->costs.push_back(
        std::make_unique<RowCost>(problem, &impl_->system, static_cast<int>(b)));
    std::vector<double*> params;
    for (int c : impl_->system.reads(static_cast<int>(b)))
      params.push_back(x->data() + problem.blocks()[c].offset);
    impl_->cp->AddResidualBlock(impl_->costs.back().get(), nullptr, params);
  }
}

EquilibriumCeresProblem::~EquilibriumCeresProblem() = default;

ceres::Problem& EquilibriumCeresProblem::ceres_problem() { return *impl_->cp; }

void EquilibriumCeresProblem::Hold(int block) {
  impl_->cp->SetParameterBlockConstant(impl_->x->data() + impl_->problem.blocks()[block].offset);
  impl_->system.set_held(block, true);
}

void EquilibriumCeresProblem::Release(int block) {
  impl_->cp->SetParameterBlockVariable(impl_->x->data() + impl_->problem.blocks()[block].offset);
  impl_->system.set_held(block, false);
}

bool EquilibriumCeresProblem::IsHeld(int block) const { return impl_->system.held(block); }

long EquilibriumCeresProblem::num_residual_assemblies() const {
  return impl_->system.residual_assemblies;
}

long EquilibriumCeresProblem::num_jacobian_assemblies() const {
  return impl_->system.jacobian_assemblies;
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Whether the energy pushes slide block b, at its stop, outward (its KKT multiplier is >= 0).
bool PushedOutward(const Block& b, double value, double gradient) {
  return AtBound(b, value) && ((value > 0 && gradient < 0) || (value < 0 && gradient > 0));
}

void ClampSlides(const Problem& problem, VecX* x) {
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kSlide)
      (*x)[b.offset] = std::clamp((*x)[b.offset], b.lower, b.upper);
}

// ---- Newton phase ----------------------------------------------------------------------------

// The Newton step xi (tangent coordinates of Retract: omega for quaternions) at the point where
// `system` was assembled with its Jacobian: J_t xi = -R, J_t = (dR/dx_ambient) dq/domega. A
// held slide keeps its value (identity row, no column). False if J_t is singular.
bool NewtonStep(const Problem& problem, const System& system, const VecX& x, VecX* xi) {
  const auto& blocks = problem.blocks();
  std::vector<Eigen::Triplet<double>> triplets;
  VecX rhs = VecX::Zero(problem.tangent_size());
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& rb = blocks[b];
    if (system.held(static_cast<int>(b))) {
      triplets.emplace_back(rb.tangent_offset, rb.tangent_offset, 1.0);
      continue;
    }
    rhs.segment(rb.tangent_offset, rb.tangent_size) = -system.residual(static_cast<int>(b));
    const std::vector<int>& reads = system.reads(static_cast<int>(b));
    for (size_t k = 0; k < reads.size(); ++k) {
      const Block& cb = blocks[reads[k]];
      if (system.held(reads[k])) continue;
      Eigen::MatrixXd J = system.jacobian(static_cast<int>(b), static_cast<int>(k));
      if (cb.kind == BlockKind::kQuaternion) J = J * QuaternionTangentMap(x.data() + cb.offset);
      for (int i = 0; i < J.rows(); ++i)
        for (int j = 0; j < J.cols(); ++j)
          if (J(i, j) != 0)
            triplets.emplace_back(rb.tangent_offset + i, cb.tangent_offset + j, J(i, j));
    }
  }
  Eigen::SparseMatrix<double> Jt(problem.tangent_size(), problem.tangent_size());
  Jt.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(Jt);
  if (lu.info() != Eigen::Success) return false;
  *xi = lu.solve(rhs);
  return lu.info() == Eigen::Success && xi->allFinite();
}

// The active set of the stops (33) at x: a slide on its stop that the energy gradient g pushes
// outward is held (its step is zero and its row dropped: the KKT condition); others are free.
void HoldPushedSlides(const Problem& problem, const VecX& x, const VecX& g, System* system) {
  for (size_t i = 0; i < problem.blocks().size(); ++i) {
    const Block& b = problem.blocks()[i];
    if (b.kind == BlockKind::kSlide)
      system->set_held(static_cast<int>(i), PushedOutward(b, x[b.offset], g[b.tangent_offset]));
  }
}

// Dimensionless size of a tangent step: max |xi_i|, lengths divided by the chain length.
double StepSize(const Problem& problem, const VecX& xi) {
  double s = 0;
  for (const Block& b : problem.blocks()) {
    const double unit = b.kind == BlockKind::kPosition || b.kind == BlockKind::kSlide
                            ? problem.length_scale()
                            : 1.0;
    s = std::max(s,
                 xi.segment(b.tangent_offset, b.tangent_size).lpNorm<Eigen::Infinity>() / unit);
  }
  return s;
}

struct NewtonResult {
  int steps = 0;
  double best_residual = 0;
  long residual_assemblies = 0, jacobian_assemblies = 0;
  std::string stop;  // why the phase ended
};

// Full Newton steps x <- Retract(x, xi), deliberately without a merit function: from a
// stress-free start a large deflection makes the first steps overshoot through the stiff
// (axial, shear) modes, the residual rising by 1e4 before falling (header comment), and any
// monotone acceptance rejects exactly those steps. A watchdog ends the phase when the smallest
// residual seen has not decreased for kWatchdogSteps steps (the one-turn roll-up with the
// helicoidal kinematics first beats its initial residual at step 7, converging at step 13);
// *x is then that best iterate. If all those steps were below kRoundingStep, Newton has
// converged as far as the rounding of the residual allows (about eps EA/h L / F_s: 1.4e-10 for
// two_link_pivot.yaml at N = 32, 1.1e-9 at N = 256; the iterates there differ in the last bits
// and their residuals by +-50%, the best is kept), and no globalisation can do better: the
// phase ends with stop "rounding floor".
NewtonResult RunNewton(const Problem& problem, const SolverOptions& options,
                       const EnergyModel& energy, double max_seconds, VecX* x, Report* report) {
  constexpr int kWatchdogSteps = 10;
  constexpr double kRoundingStep = 1e-11;  // measured at the floor: 1e-15 .. 1e-13
  const Clock::time_point t0 = Clock::now();
  System system(problem);
  NewtonResult out;
  VecX best = *x;
  double best_r = std::numeric_limits<double>::infinity(), largest_since_best = 0;
  for (int since_best = 0;; ++out.steps) {
    VecX g, xi, next;
    const double e = energy.Gradient(*x, &g);
    const double r = EquilibriumResidual(problem, *x, g);
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(r);
      report->energy_trajectory.push_back(e);
    }
    if (options.verbose)
      std::cerr << "  newton " << out.steps << "  energy " << e << "  residual " << r << "\n";
    if (r < best_r) {
      best_r = r;
      best = *x;
      since_best = 0;
      largest_since_best = 0;
    } else {
      ++since_best;
    }
    if (!std::isfinite(r)) out.stop = "non-finite residual";
    else if (r <= options.tolerance) out.stop = "converged";
    else if (since_best >= kWatchdogSteps)
      out.stop = largest_since_best < kRoundingStep ? "rounding floor" : "watchdog";
    else if (out.steps >= options.max_iterations) out.stop = "max_iterations";
    else if (SecondsSince(t0) >= max_seconds) out.stop = "max_time";
    if (!out.stop.empty()) break;
    HoldPushedSlides(problem, *x, g, &system);
    system.Assemble(*x, true);
    if (!NewtonStep(problem, system, *x, &xi)) {
      out.stop = "singular tangent stiffness";
      break;
    }
    largest_since_best = std::max(largest_since_best, StepSize(problem, xi));
    Retract(problem, *x, xi, &next);
    ClampSlides(problem, &next);
    *x = next;
  }
  *x = best;
  out.best_residual = best_r;
  out.residual_assemblies = system.residual_assemblies;
  out.jacobian_assemblies = system.jacobian_assemblies;
  return out;
}

// ---- Ceres trust-region phase ------------------------------------------------------------------

// Whether slide block b is on its stop or within kCapture B of it, pushed outward by the energy
// gradient g. Ceres' damped steps approach a stop without reaching it (measured: 0.00999082 for
// B = 0.01 on prismatic_stop.yaml, the pass stalling there at residual 1.5e-2), so a slide that
// close is held on the stop; UpdateActiveSet releases it if the energy then pulls it off.
bool NearStop(const Block& b, double v) {
  constexpr double kCapture = 1e-3;
  return b.kind == BlockKind::kSlide && std::isfinite(b.upper) &&
         b.upper - std::abs(v) <= kCapture * b.upper;
}

bool PressesOnStop(const Block& b, double v, double g) {
  return NearStop(b, v) && ((v > 0 && g < 0) || (v < 0 && g > 0));
}

// Ends a pass as soon as a free slide presses on its stop (PressesOnStop): Ceres projects the
// steps onto the bounds, so the slide's row cannot vanish and the pass would stall; RunCeres
// then holds the slide there (UpdateActiveSet).
class StopCallback : public ceres::IterationCallback {
 public:
  StopCallback(const Problem& p, const EnergyModel& e, const VecX* x,
               const EquilibriumCeresProblem* eq)
      : problem_(p), energy_(e), x_(x), eq_(eq) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    std::vector<int> near_stop;  // free slides near a stop (then the gradient decides)
    for (size_t b = 0; b < problem_.blocks().size(); ++b) {
      const Block& blk = problem_.blocks()[b];
      if (!eq_->IsHeld(static_cast<int>(b)) && NearStop(blk, (*x_)[blk.offset]))
        near_stop.push_back(static_cast<int>(b));
    }
    if (near_stop.empty()) return ceres::SOLVER_CONTINUE;
    VecX g;
    energy_.Gradient(*x_, &g);
    for (int b : near_stop) {
      const Block& blk = problem_.blocks()[b];
      if (PressesOnStop(blk, (*x_)[blk.offset], g[blk.tangent_offset]))
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const Problem& problem_;
  const EnergyModel& energy_;
  const VecX* x_;
  const EquilibriumCeresProblem* eq_;
};

// Active set of the stops (33) between passes: holds a free slide that presses on its stop
// there, releases a held one when the energy pulls it off. True if anything changed.
bool UpdateActiveSet(const Problem& problem, const EnergyModel& energy, VecX* x,
                     EquilibriumCeresProblem* eq) {
  VecX g;
  energy.Gradient(*x, &g);
  bool changed = false;
  for (size_t i = 0; i < problem.blocks().size(); ++i) {
    const Block& b = problem.blocks()[i];
    if (b.kind != BlockKind::kSlide) continue;
    double& v = (*x)[b.offset];
    const double gi = g[b.tangent_offset];
    const int block = static_cast<int>(i);
    if (!eq->IsHeld(block) && PressesOnStop(b, v, gi)) {
      v = v > 0 ? b.upper : b.lower;
      eq->Hold(block);
      changed = true;
    } else if (eq->IsHeld(block) && ((v > 0 && gi > 0) || (v < 0 && gi < 0))) {
      eq->Release(block);
      changed = true;
    }
  }
  return changed;
}

int NumSlides(const Problem& problem) {
  const auto& blocks = problem.blocks();
  return static_cast<int>(std::count_if(blocks.begin(), blocks.end(), [](const Block& b) {
    return b.kind == BlockKind::kSlide;
  }));
}

// Ceres' trust region (LM or dogleg) on 1/2 |R|^2 from *x, in passes of the active set of the
// stops: each hold or release resumes the solve; a slide changes at most twice.
int RunCeres(const Problem& problem, const SolverOptions& options, const EnergyModel& energy,
             int max_iterations, double max_seconds, VecX* x, Report* report) {
  const Clock::time_point t0 = Clock::now();
  EquilibriumCeresProblem eq(problem, x);
  ResidualCallback callback(energy, x, options, report);
  StopCallback stop(problem, energy, x, &eq);
  ceres::Solver::Options co = CeresOptions(problem, options);
  co.callbacks = {&callback, &stop};
  int iterations = 0;
  UpdateActiveSet(problem, energy, x, &eq);
  for (int pass = 0; pass <= 2 * NumSlides(problem); ++pass) {
    co.max_num_iterations = max_iterations - iterations;
    co.max_solver_time_in_seconds = max_seconds - SecondsSince(t0);
    if (co.max_num_iterations <= 0 || co.max_solver_time_in_seconds <= 0) break;
    ceres::Solver::Summary summary;
    ceres::Solve(co, &eq.ceres_problem(), &summary);
    Report pass_report;
    FillFromCeresSummary(summary, &pass_report);
    report->status = pass_report.status;
    report->message = "Ceres: " + pass_report.message;
    iterations += pass_report.iterations;
    if (EquilibriumResidual(energy, *x) <= options.tolerance) break;
    if (!UpdateActiveSet(problem, energy, x, &eq)) break;
  }
  report->gradient_evaluations += eq.num_residual_assemblies() + eq.num_jacobian_assemblies();
  report->jacobian_evaluations += eq.num_jacobian_assemblies();
  return iterations;
}

}  // namespace

void CeresEquilibriumSolver::DoSolve(const Problem& problem, const SolverOptions& options,
                                     VecX* x, Report* report) const {
  const Clock::time_point t0 = Clock::now();
  EnergyModel energy(problem);
  int iterations = 0;
  bool done = false;
  if (newton_phase_) {
    const NewtonResult n = RunNewton(problem, options, energy, options.max_seconds, x, report);
    iterations = n.steps;
    report->gradient_evaluations += n.residual_assemblies + n.jacobian_assemblies;
    report->jacobian_evaluations += n.jacobian_assemblies;
    char best[32];
    std::snprintf(best, sizeof best, "%.3g", n.best_residual);
    report->message = "Newton: " + n.stop + " after " + std::to_string(n.steps) +
                      " steps, smallest residual " + best;
    report->status = n.stop == "converged"        ? SolverStatus::kConverged
                     : n.stop == "max_iterations" ? SolverStatus::kMaxIterations
                     : n.stop == "max_time"       ? SolverStatus::kMaxTime
                                                  : SolverStatus::kFailed;
    done = n.stop != "watchdog" && n.stop != "singular tangent stiffness" &&
           n.stop != "non-finite residual";
  }
  if (!done) {  // the globalisation: Ceres' trust region from the best Newton iterate
    const std::string newton = report->message;
    iterations += RunCeres(problem, options, energy, options.max_iterations - iterations,
                           options.max_seconds - SecondsSince(t0), x, report);
    if (newton_phase_) report->message = newton + "; then " + report->message;
  }
  report->iterations = iterations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
  report->energy_evaluations += energy.num_energy_evaluations;
}

}  // namespace jb
