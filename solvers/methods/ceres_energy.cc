// SPDX-License-Identifier: MIT
#include "solvers/methods/ceres_energy.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/terms.h"
#include "solvers/budget.h"
#include "solvers/methods/ceres_common.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// Holds (sets constant, on the stop) every slide near its stop whose energy gradient pushes it
// outward, and releases held slides pulled inward; true if anything changed.
bool HoldSlidesAtStops(const Problem& problem, const EnergyModel& energy, VecX* x,
                       ceres::Problem* cp) {
  VecX g;
  energy.Gradient(*x, &g);
  bool changed = false;
  // Ceres' projected steps approach a stop without reaching it (0.00999 for B = 0.01): within
  // kNearStop B of it counts, and the slide is moved onto the stop.
  constexpr double kNearStop = 1e-2;
  for (const Block& b : problem.blocks()) {
    double* p = x->data() + b.offset;
    const double gi = g[b.tangent_offset];
    if (b.kind != BlockKind::kSlide || !std::isfinite(b.upper)) continue;
    if (cp->IsParameterBlockConstant(p)) {
      if (PulledInward(b, *p, gi)) {  // held, but now pulled off the stop: release it
        cp->SetParameterBlockVariable(p);
        changed = true;
      }
      continue;
    }
    if (PushedOutward(b, *p, gi, kNearStop)) {
      *p = StopSide(b, *p, kNearStop) > 0 ? b.upper : b.lower;
      cp->SetParameterBlockConstant(p);
      changed = true;
    }
  }
  return changed;
}

// Polishing steps, accepted while the convergence measure decreases: the Newton correction of
// the measure itself (x <- Retract(x, -K^-1 g) on the exact tangent, solvers/measure/convergence.h)
// where the tangent is positive definite, else a Gauss-Newton step on the same sum of squares.
// Near the minimiser the trust region cannot resolve progress any more: a step that lowers the
// residual from 1e-9 to 1e-10 changes a cost of order 1 by ~1e-20, below its rounding, so LM
// rejects it (measured: stalls at 1.7e-10 on data/scenes/cylindrical.yaml and 6e-10 on the
// stiff axial chain of prismatic_stop.yaml). Gauss-Newton alone converges only linearly where
// the residuals stay large (the compressed elastica: it stalled at 1e-9 on elastica-30), the
// Newton correction quadratically. Returns the number of accepted steps; with
// record_trajectory each accepted step's residual and energy are appended to the report (the
// Ceres iterations' are appended by ResidualCallback).
int Polish(const Problem& problem, const ConvergenceMeasure& measure, const SolverOptions& options,
           VecX* x, ceres::Problem* cp, Report* report) {
  ceres::Problem::EvaluateOptions eo;
  std::vector<const Block*> free_blocks;
  for (const Block& b : problem.blocks()) {
    double* p = x->data() + b.offset;
    if (cp->IsParameterBlockConstant(p)) continue;
    eo.parameter_blocks.push_back(p);
    free_blocks.push_back(&b);
  }
  const VecX scale = TangentScale(problem);
  ConvergenceReport m = measure.Measure(*x);
  int accepted = 0;
  for (int k = 0; k < 200 && m.residual > options.tolerance; ++k) {  // while the residual falls
    VecX xi = VecX::Zero(problem.tangent_size());
    if (m.tangent_positive_definite) {
      xi = -scale.cwiseProduct(m.correction);
      for (const Block& b : problem.blocks())  // held (constant) blocks stay
        if (cp->IsParameterBlockConstant(x->data() + b.offset))
          xi.segment(b.tangent_offset, b.tangent_size).setZero();
    } else {
      std::vector<double> res;
      ceres::CRSMatrix crs;
      cp->Evaluate(eo, nullptr, &res, nullptr, &crs);
      Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> J(
          crs.num_rows, crs.num_cols, static_cast<int>(crs.values.size()), crs.rows.data(),
          crs.cols.data(), crs.values.data());
      const Eigen::SparseMatrix<double> JtJ = Eigen::SparseMatrix<double>(J.transpose()) * J;
      const VecX rhs = -(J.transpose() * Eigen::Map<const VecX>(res.data(), res.size()));
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(JtJ);
      if (ldlt.info() != Eigen::Success) break;
      const VecX d = ldlt.solve(rhs);
      int col = 0;
      for (const Block* b : free_blocks) {  // Ceres' quaternion tangent is omega / 2
        const double f = b->kind == BlockKind::kQuaternion ? 2.0 : 1.0;
        for (int i = 0; i < b->tangent_size; ++i) xi[b->tangent_offset + i] = f * d[col++];
      }
    }
    VecX x_new;
    Retract(problem, *x, xi, &x_new);
    for (const Block* b : free_blocks)
      if (b->kind == BlockKind::kSlide)
        x_new[b->offset] = std::clamp(x_new[b->offset], b->lower, b->upper);
    const ConvergenceReport m1 = measure.Measure(x_new);
    if (!(m1.residual < m.residual)) break;
    *x = x_new;  // the Ceres problem reads the blocks from *x
    m = m1;
    ++accepted;
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(m.residual);
      report->energy_trajectory.push_back(EnergyModel(problem).Energy(*x));
    }
  }
  return accepted;
}

}  // namespace

// Its options: those of CeresOptions (solvers/methods/ceres_common.h).
std::vector<OptionSpec> CeresEnergySolver::OptionSpecs() const { return CeresOptionSpecs(); }

void CeresEnergySolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                                Report* report) const {
  std::string why;
  if (!HasSquaresForm(problem, &why)) {
    report->status = SolverStatus::kInvalidInput;
    report->message = "ceres-energy: " + why;
    return;
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  ceres::QuaternionManifold quaternion;
  AddParameterBlocks(problem, x, &quaternion, &cp);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (size_t t = 0; t < problem.terms().size(); ++t) {
    auto cost = MakeSquaresCost(problem, problem.terms()[t]);
    if (!cost) continue;
    cp.AddResidualBlock(cost.get(), nullptr, TermBlockPointers(problem, static_cast<int>(t), x));
    costs.push_back(std::move(cost));
  }
  const Budget budget(options);
  EnergyModel energy(problem);
  const ConvergenceMeasure measure(problem);
  // Four iterations below sqrt(tolerance) without halving the measure hand over to the polish
  // (ResidualCallback). Without the rule Ceres takes 35 steps at a measure of 5.5e-9 on the
  // cantilever at N = 1e5 (bench/micro/scale_benchmark.cc), and 25 at 3.6e-10 on
  // data/scenes/two_link_pivot.yaml, before its parameter tolerance ends the pass.
  constexpr int kStallIterations = 4;
  ResidualCallback callback(measure, x, options, report, kStallIterations);
  ceres::Solver::Options co = CeresOptions(problem, options);
  co.callbacks.push_back(&callback);
  // Active set for the stops (33): Ceres projects steps onto the bounds, which stalls once a
  // slide presses on its stop. A slide found at its bound with an outward gradient is held
  // there and the solve resumed; the shared residual is the KKT residual, so the result is
  // checked as a whole either way.
  // With stops, the first pass is short (kStopProbeIterations): a slide pressing on its stop
  // shows within a few steps, and Ceres' projected steps would otherwise crawl along the bound
  // (measured: 148 iterations on data/scenes/prismatic_stop.yaml).
  constexpr int kStopProbeIterations = 15;
  const bool stops = std::any_of(problem.blocks().begin(), problem.blocks().end(), [](auto& b) {
    return b.kind == BlockKind::kSlide && std::isfinite(b.upper);
  });
  int iterations = 0;
  int resumed = 0;  // 1 after a stall the polish did not finish: one more pass, not a probe
  for (int pass = 0; pass <= problem.num_joints() + (stops ? 1 : 0) + resumed; ++pass) {
    const bool probe = stops && pass == 0 && options.max_iterations > kStopProbeIterations;
    co.max_num_iterations = probe ? kStopProbeIterations : budget.iterations_left(iterations);
    co.max_solver_time_in_seconds = budget.seconds_left();
    if (budget.Stop(iterations, report)) break;
    ceres::Solver::Summary summary;
    ceres::Solve(co, &cp, &summary);
    FillFromCeresSummary(summary, report);
    iterations += report->iterations;
    if (callback.stalled()) {
      report->status = SolverStatus::kFailed;
      report->message = "Ceres stalled: " + std::to_string(kStallIterations) +
                        " iterations without halving the measure near the minimiser";
    }
    if (report->converged()) break;
    if (probe && report->status == SolverStatus::kMaxIterations) {
      HoldSlidesAtStops(problem, energy, x, &cp);
      continue;  // resume (held or not) with the remaining iterations
    }
    if (report->status == SolverStatus::kFailed) {
      const int polished = Polish(problem, measure, options, x, &cp, report);
      iterations += polished;
      if (polished > 0)
        report->message +=
            "; then " + std::to_string(polished) + " Newton (or Gauss-Newton) polishing steps";
      if (measure.Measure(*x).residual <= options.tolerance) break;
      if (callback.stalled()) {  // the polish did not finish it: resume Ceres without the rule
        callback.DisableStall();
        resumed = 1;
        HoldSlidesAtStops(problem, energy, x, &cp);
        continue;
      }
    }
    if (!HoldSlidesAtStops(problem, energy, x, &cp)) break;
  }
  report->iterations = iterations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
  report->jacobian_evaluations += measure.tangent().num_hessian_evaluations;
}

}  // namespace jb
