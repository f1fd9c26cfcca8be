// SPDX-License-Identifier: MIT
#include "solvers/methods/explicit_flow.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "models/energy_model.h"
#include "solvers/budget.h"
#include "solvers/measure/convergence.h"
#include "solvers/stops/slide_stops.h"

namespace jb {

using Vec6 = Eigen::Matrix<double, 6, 1>;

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

// Slides at a stop pushed outward by the gradient are held (the KKT rule of the measure).
void HoldSlides(const Problem& problem, const VecX& x, FlowWorkspace* ws) {
  ws->pg = ws->g;
  for (size_t i = 0; i < ws->coordinate_blocks.size(); ++i) {
    const Block& b = problem.blocks()[ws->coordinate_blocks[i]];
    ws->held[i] = PushedOutward(b, x[b.offset], ws->g[b.tangent_offset]);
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

}  // namespace

void RunExplicitFlow(const Problem& problem, FlowMetric metric, const SolverOptions& options,
                     const GradientFlowSettings& settings, VecX* x, Report* report) {
  const Budget budget(options);
  EnergyModel energy(problem);
  FlowWorkspace ws(problem, metric);
  const FlowTrace trace{options, settings, report};
  if (options.record_trajectory) {
    const size_t n = static_cast<size_t>(std::min(options.max_iterations, 1 << 16)) + 1;
    report->residual_trajectory.reserve(n);
    report->energy_trajectory.reserve(n);
  }
  for (const Block& b : problem.blocks())  // start inside the stops
    if (b.kind == BlockKind::kSlide) (*x)[b.offset] = std::clamp((*x)[b.offset], b.lower, b.upper);

  energy.Gradient(*x, &ws.g);
  double e = energy.Energy(*x);
  // The convergence measure (solvers/measure/convergence.h) costs about one tangent assembly and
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
    if (budget.Stop(iteration, report)) break;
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
      tau = settings.barzilai_borwein && tau_bb > 0 ? tau_bb : kGrow * tau;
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
    } else if (settings.observer) {
      settings.observer(iteration, *x);
    }
  }
  report->iterations = iteration;
  report->energy_evaluations += energy.num_energy_evaluations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
}

}  // namespace jb
