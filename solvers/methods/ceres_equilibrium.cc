// SPDX-License-Identifier: MIT
#include "solvers/methods/ceres_equilibrium.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "models/energy_model.h"
#include "solvers/budget.h"
#include "solvers/methods/ceres_common.h"
#include "solvers/methods/equilibrium_ceres_problem.h"
#include "solvers/methods/equilibrium_newton.h"
#include "solvers/methods/trust_region.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// Ceres' damped steps approach a stop without reaching it (0.00999082 for B = 0.01 on
// data/scenes/prismatic_stop.yaml, the pass stalling there): a slide within kCapture B of a stop
// counts as on it, is held there, and is released if the energy then pulls it off.
constexpr double kCapture = 1e-3;

bool NearStop(const Block& b, double v) { return StopSide(b, v, kCapture) != 0; }
bool PressesOnStop(const Block& b, double v, double g) { return PushedOutward(b, v, g, kCapture); }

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
    } else if (eq->IsHeld(block) && PulledInward(b, v, gi)) {
      eq->Release(block);
      changed = true;
    }
  }
  return changed;
}

int NumSlides(const Problem& problem) {
  const auto& blocks = problem.blocks();
  return static_cast<int>(std::count_if(
      blocks.begin(), blocks.end(), [](const Block& b) { return b.kind == BlockKind::kSlide; }));
}

// Ceres' trust region (LM or dogleg) on 1/2 |R|^2 from *x, in passes of the active set of the
// stops: each hold or release resumes the solve; a slide changes at most twice.
int RunCeres(const Problem& problem, const SolverOptions& options, const EnergyModel& energy,
             const Budget& budget, int iterations_before, VecX* x, Report* report) {
  EquilibriumCeresProblem eq(problem, x);
  const ConvergenceMeasure measure(problem);
  ResidualCallback callback(measure, x, options, report);
  StopCallback stop(problem, energy, x, &eq);
  ceres::Solver::Options co = CeresOptions(problem, options);
  co.callbacks = {&callback, &stop};
  int iterations = 0;
  UpdateActiveSet(problem, energy, x, &eq);
  for (int pass = 0; pass <= 2 * NumSlides(problem); ++pass) {
    co.max_num_iterations = budget.iterations_left(iterations_before + iterations);
    co.max_solver_time_in_seconds = budget.seconds_left();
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

// Its options: those of its Ceres phase, CeresOptions (solvers/methods/ceres_common.h).
std::vector<OptionSpec> CeresEquilibriumSolver::OptionSpecs() const { return CeresOptionSpecs(); }

void CeresEquilibriumSolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                                     Report* report) const {
  const Budget budget(options);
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
    const TrustRegionResult tr =
        RunTrustRegion(problem, options, trs, budget, 0, x, report, &measure);
    iterations = tr.iterations;
    start = "newton-rtr: " + std::to_string(tr.iterations) + " steps (" + ToString(tr.stop) + "); ";
    const NewtonResult n = RunNewton(problem, options, measure, budget, iterations, x, report);
    iterations += n.steps;
    report->gradient_evaluations += n.residual_assemblies + n.jacobian_assemblies;
    report->jacobian_evaluations += n.jacobian_assemblies;
    char best[32];
    std::snprintf(best, sizeof best, "%.3g", n.best_residual);
    report->message = start + "Newton: " + ToString(n.stop) + " after " + std::to_string(n.steps) +
                      " steps, smallest residual " + best;
    report->status = ToStatus(n.stop);
    // A cap, the tolerance or the rounding floor end the solve; a stalled or broken Newton
    // phase hands over to Ceres.
    done = n.stop != StopReason::kWatchdog && n.stop != StopReason::kSingularTangent &&
           n.stop != StopReason::kNonFinite;
  }
  if (!done) {  // the globalisation: Ceres' trust region from the best Newton iterate
    const std::string newton = report->message;
    iterations += RunCeres(problem, options, energy, budget, iterations, x, report);
    if (newton_phase_) report->message = newton + "; then " + report->message;
  }
  report->iterations = iterations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
  report->energy_evaluations += energy.num_energy_evaluations;
}

}  // namespace jb
