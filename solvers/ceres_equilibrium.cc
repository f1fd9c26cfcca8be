// SPDX-License-Identifier: MIT
#include "solvers/ceres_equilibrium.h"

#include "solvers/cancel.h"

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
#include "solvers/newton_rtr.h"
#include "solvers/residual.h"
#include "solvers/slide_bounds.h"
#include "models/chord_retraction.h"

namespace jb {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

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
    std::vector<RowMatrix> Jt;  // tangent rows x tangent columns, per block read
  };
  int Slot(int b, int c) const;
  void ScatterHessian(const SparseMatrix& H);
  void FinishRows(const VecX& x, bool with_jacobian);

  const Problem& problem_;
  TangentModel tangent_;
  std::vector<Row> rows_;
  std::vector<int> block_of_;  // block of each tangent coordinate
  VecX g_;
  SparseMatrix H_;
  bool has_jacobian_ = false, stale_ = true;
};

System::System(const Problem& problem)
    : problem_(problem), tangent_(problem), rows_(problem.blocks().size()) {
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
    for (int c : row.reads) {
      row.J.push_back(RowMatrix::Zero(blocks[b].tangent_size, blocks[c].size));
      row.Jt.push_back(RowMatrix::Zero(blocks[b].tangent_size, blocks[c].tangent_size));
    }
    for (int k = 0; k < blocks[b].tangent_size; ++k) block_of_.push_back(static_cast<int>(b));
  }
}

int System::Slot(int b, int c) const {
  const auto& r = rows_[b].reads;
  const auto it = std::find(r.begin(), r.end(), c);
  return it == r.end() ? -1 : static_cast<int>(it - r.begin());
}

// The rows are the tangent gradient (models/tangent_model.h) and their Jacobian its exact
// tangent stiffness H (symmetric: at a root it is dR/dxi, and J^T R is exact everywhere since
// the difference, (1/2) [g_q]x on each rotation block, annihilates g_q). Ceres multiplies the
// ambient Jacobian by its PlusJacobian 2 P(q) (d = omega / 2), P = QuaternionTangentMap with
// P^T P = I / 4: the ambient columns 4 H P^T give back 2 H, the Jacobian in d.
void System::Assemble(const VecX& x, bool with_jacobian) {
  if (with_jacobian) {
    tangent_.Assemble(x, &g_, &H_);
    ScatterHessian(H_);
  } else {
    tangent_.Gradient(x, &g_);
  }
  FinishRows(x, with_jacobian);
  has_jacobian_ = with_jacobian;
  stale_ = false;
  ++(with_jacobian ? jacobian_assemblies : residual_assemblies);
}

void System::ScatterHessian(const SparseMatrix& H) {
  for (Row& row : rows_)
    for (RowMatrix& J : row.Jt) J.setZero();
  const auto& blocks = problem_.blocks();
  for (int j = 0; j < H.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(H, j); it; ++it) {
      const int i = it.row(), bi = block_of_[i], bj = block_of_[j];
      const int li = i - blocks[bi].tangent_offset, lj = j - blocks[bj].tangent_offset;
      rows_[bi].Jt[Slot(bi, bj)](li, lj) += it.value();
      if (i != j) rows_[bj].Jt[Slot(bj, bi)](lj, li) += it.value();
    }
  }
}

void System::FinishRows(const VecX& x, bool with_jacobian) {
  const auto& blocks = problem_.blocks();
  for (size_t b = 0; b < rows_.size(); ++b) {
    Row& row = rows_[b];
    const double s = row.held ? 0.0 : row.scale;
    row.r = s * g_.segment(blocks[b].tangent_offset, blocks[b].tangent_size);
    if (!with_jacobian) continue;
    for (size_t k = 0; k < row.reads.size(); ++k) {
      const Block& c = blocks[row.reads[k]];
      if (c.kind == BlockKind::kQuaternion)
        row.J[k] = (4.0 * s) * row.Jt[k] * QuaternionTangentMap(x.data() + c.offset).transpose();
      else
        row.J[k] = s * row.Jt[k];
    }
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

// Full Newton steps x <- R(x, xi) (the chord-rotating retraction, models/chord_retraction.h),
// deliberately without a merit function: from a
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
                       const ConvergenceMeasure& measure, double max_seconds, VecX* x,
                       Report* report) {
  constexpr int kWatchdogSteps = 10;
  constexpr double kRoundingStep = 1e-11;  // measured at the floor: 1e-15 .. 1e-13
  const Clock::time_point t0 = Clock::now();
  System system(problem);
  const ChordRetraction retraction(problem, measure.tangent().pattern());
  NewtonResult out;
  VecX best = *x;
  double best_r = std::numeric_limits<double>::infinity(), largest_since_best = 0;
  for (int since_best = 0;; ++out.steps) {
    VecX g, xi, next;
    SparseMatrix H;
    const double e = measure.tangent().Assemble(*x, &g, &H);
    const double r = measure.Measure(*x, g, H).residual;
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
    else if (CancelRequested()) out.stop = "interrupted";
    if (!out.stop.empty()) break;
    HoldPushedSlides(problem, *x, g, &system);
    system.Assemble(*x, true);
    if (!NewtonStep(problem, system, *x, &xi)) {
      out.stop = "singular tangent stiffness";
      break;
    }
    largest_since_best = std::max(largest_since_best, StepSize(problem, xi));
    retraction.Retract(*x, xi, &next);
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
  const ConvergenceMeasure measure(problem);
  ResidualCallback callback(measure, x, options, report);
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
    if (measure.Measure(*x).residual <= options.tolerance) break;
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
  const ConvergenceMeasure measure(problem);
  int iterations = 0;
  bool done = false;
  std::string start;
  if (newton_phase_) {
    // The globalisation from a stress-free start: newton-rtr steps until a full Newton step
    // with a positive definite tangent has been accepted and the correction is below
    // kHandoff (the basin of Newton's quadratic convergence), so that the square system is
    // not solved from a point where Newton overshoots or heads for an unstable root.
    constexpr double kHandoff = 1e-3;
    TrustRegionSettings trs;
    trs.handoff = kHandoff;
    const TrustRegionResult tr = RunTrustRegion(problem, options, trs, x, report);
    iterations = tr.iterations;
    start = "newton-rtr: " + std::to_string(tr.iterations) + " steps (" + tr.stop + "); ";
    const NewtonResult n = RunNewton(problem, options, measure,
                                     options.max_seconds - SecondsSince(t0), x, report);
    iterations += n.steps;
    report->gradient_evaluations += n.residual_assemblies + n.jacobian_assemblies;
    report->jacobian_evaluations += n.jacobian_assemblies;
    char best[32];
    std::snprintf(best, sizeof best, "%.3g", n.best_residual);
 report->message = start + "Newton: " + n.stop + " after " + std::to_string(n.steps) +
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
