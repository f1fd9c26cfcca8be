// SPDX-License-Identifier: MIT
#include "solvers/methods/ceres_common.h"

#include <cmath>
#include <iostream>

#include "solvers/cancel.h"
#include "solvers/measure/force_residual.h"

namespace jb {

void AddParameterBlocks(const Problem& problem, VecX* x, ceres::Manifold* quaternion_manifold,
                        ceres::Problem* cp) {
  for (const Block& b : problem.blocks()) {
    double* p = x->data() + b.offset;
    cp->AddParameterBlock(p, b.size);
    if (b.kind == BlockKind::kQuaternion) cp->SetManifold(p, quaternion_manifold);
    if (b.kind == BlockKind::kSlide && std::isfinite(b.upper)) {
      p[0] = std::clamp(p[0], b.lower, b.upper);
      cp->SetParameterLowerBound(p, 0, b.lower);
      cp->SetParameterUpperBound(p, 0, b.upper);
    }
  }
}

std::vector<double*> TermBlockPointers(const Problem& problem, int t, VecX* x) {
  std::vector<double*> ptrs;
  for (int b : problem.terms()[t].blocks) ptrs.push_back(x->data() + problem.blocks()[b].offset);
  return ptrs;
}

std::vector<OptionSpec> CeresOptionSpecs() {
  return {
      OptionSpec::Choice("trust_region", "lm", {"lm", "dogleg"},
                         "Ceres' trust-region strategy: Levenberg-Marquardt or dogleg")
          .Labelled(),
      OptionSpec::Choice("linear_solver", "auto", {"auto", "dense-qr", "sparse-cholesky"},
                         "Ceres' linear solver; auto: dense QR up to 24 tangent unknowns, else "
                         "sparse normal Cholesky"),
  };
}

ceres::Solver::Options CeresOptions(const Problem& problem, const SolverOptions& options) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type =
      options.Choice("trust_region") == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  const std::string& linear_solver = options.Choice("linear_solver");
  const bool dense =
      linear_solver == "dense-qr" || (linear_solver == "auto" && problem.tangent_size() <= 24);
  o.linear_solver_type = dense ? ceres::DENSE_QR : ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = options.max_iterations;
  o.max_solver_time_in_seconds = options.max_seconds;
  // Dense QR only for tiny problems: measured 166 ms against 13 ms for sparse normal Cholesky
  // on the two-link pivot at N = 16 (tangent size 192; bench/micro/solve_benchmark.cc).
  // Convergence is decided by the shared residual (ResidualCallback); Ceres' own tests only
  // stop a solve that cannot make progress any more.
  o.function_tolerance = 1e-18;
  o.gradient_tolerance = 1e-30;
  o.parameter_tolerance = 1e-18;
  o.num_threads = 1;
  o.use_nonmonotonic_steps = true;
  o.update_state_every_iteration = true;
  o.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

ceres::CallbackReturnType ResidualCallback::operator()(const ceres::IterationSummary& s) {
  VecX g;
  SparseMatrix H;
  const double e = measure_.tangent().Assemble(*x_, &g, &H);
  const double r = measure_.Measure(*x_, g, H).residual;
  if (options_.record_trajectory) {
    report_->residual_trajectory.push_back(r);
    report_->energy_trajectory.push_back(e);
  }
  if (options_.verbose)
    std::cerr << "  iteration " << s.iteration << "  energy " << e << "  residual " << r
              << (s.step_is_successful ? "" : "  (step rejected)") << "\n";
  if (r <= options_.tolerance) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  if (s.iteration == 0) stalled_ = false;  // a new Ceres solve
  if (s.iteration == 0 || r <= 0.5 * reference_) {
    reference_ = r;
    since_halved_ = 0;
  } else {
    ++since_halved_;
  }
  if (stall_iterations_ > 0 && since_halved_ >= stall_iterations_ &&
      r <= std::sqrt(options_.tolerance)) {
    stalled_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;  // keeps the state (ceres_common.h)
  }
  return CancelRequested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
}

void FillFromCeresSummary(const ceres::Solver::Summary& summary, Report* report) {
  report->iterations = static_cast<int>(summary.iterations.size()) - 1;
  report->energy_evaluations += summary.num_residual_evaluations;
  report->jacobian_evaluations += summary.num_jacobian_evaluations;
  switch (summary.termination_type) {
    case ceres::USER_SUCCESS:
      report->status = SolverStatus::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      report->status = summary.message.find("time") != std::string::npos
                           ? SolverStatus::kMaxTime
                           : SolverStatus::kMaxIterations;
      break;
    default:
      report->status = SolverStatus::kFailed;
  }
  report->message = summary.message;
}

}  // namespace jb
