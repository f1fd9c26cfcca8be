// SPDX-License-Identifier: MIT
#include "solvers/methods/implicit_flow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "models/chord_retraction.h"
#include "solvers/budget.h"
#include "solvers/linalg/stiffness_factor.h"
#include "solvers/measure/convergence.h"
#include "solvers/measure/force_residual.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

constexpr double kArmijo = 1e-4;
constexpr double kFirstStep = 0.1;  // metric length of the first step
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRoundingRegime = 1024;  // as the explicit flow (solvers/methods/explicit_flow.h)
constexpr double kLargestInverseStep = 1e300;

// The stop at double precision: status kFailed with the residual reached.
void AtFloor(const char* why, double residual, Report* report) {
  std::ostringstream os;
  os << "the energy cannot be decreased further at double precision (" << why << " " << residual
     << ")";
  report->status = SolverStatus::kFailed;
  report->message = os.str();
}

}  // namespace

void RunImplicitFlow(const Problem& problem, const SparseMatrix& G, const SolverOptions& options,
                     const std::function<void(int, const VecX&)>& observer, VecX* x,
                     Report* report) {
  const Budget budget(options);
  const ConvergenceMeasure measure(problem);
  const TangentModel& tangent = measure.tangent();
  StiffnessFactor& factor = measure.factor();  // shared with the measure (refactored after it)
  factor.set_shift_metric(G);
  const ChordRetraction retraction(problem, tangent.pattern());
  ClampSlides(problem, x);

  VecX g, g_new, xi, x_new(x->size());
  SparseMatrix H, H_new;
  double e = tangent.Assemble(*x, &g, &H);
  double residual = measure.Measure(*x, g, H).residual;
  // The step's matrix is the pull-back Hessian for the chord retraction; the measure keeps K.
  retraction.AddCurvature(*x, g, &H);
  double inv_tau = 0;
  auto record = [&](int iteration) {
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(residual);
      report->energy_trajectory.push_back(e);
    }
    if (observer) observer(iteration, *x);
    if (options.verbose)
      std::cerr << "  iteration " << iteration << "  energy " << e << "  residual " << residual
                << "  1/tau " << inv_tau << "\n";
  };
  record(0);

  // 1 / tau from the metric length of the gradient, |dJ_0|_{G^-1}^2 = (S g) . G_hat^-1 (S g): the
  // first step, and a cap on 1 / tau at every step, so that 1 / tau = O(|dJ_0|) and the
  // perturbation of Newton's step is O(|xi|^2): the tail is quadratic (Levenberg-Marquardt
  // with mu proportional to the residual, Yamashita and Fukushima 2001).
  StiffnessFactor metric_only(problem, tangent.pattern());  // factors G_hat = S G S itself
  std::vector<int> metric_held = {-1};
  auto inverse_step_cap = [&](const std::vector<int>& held) {
    if (held != metric_held) {
      metric_only.Factorize(G, held, 0.0);
      metric_held = held;
    }
    const VecX z = metric_only.SolveScaled(g);
    const double gd = metric_only.scale().cwiseProduct(g).dot(z);
    return std::isfinite(gd) && gd > 0 ? std::sqrt(gd) / kFirstStep : 0.0;
  };
  inv_tau = inverse_step_cap(ActiveStops(problem, *x, g));
  if (!(inv_tau > 0)) inv_tau = 1.0;

  int iteration = 0;
  report->status = SolverStatus::kConverged;
  while (residual > options.tolerance) {
    if (budget.Stop(iteration, report)) break;
    if (!(inv_tau < kLargestInverseStep)) {
      AtFloor("step underflow at residual", residual, report);
      break;
    }
    std::vector<int> held = ActiveStops(problem, *x, g);
    ++report->jacobian_evaluations;
    if (!factor.Factorize(H, held, inv_tau) || !factor.positive_definite()) {
      inv_tau *= 8;
      continue;
    }
    xi = -factor.ToTangent(factor.SolveScaled(g));
    bool definite = true;
    for (std::vector<int> blocked = BlockedSlides(problem, *x, xi, held);
         definite && !blocked.empty(); blocked = BlockedSlides(problem, *x, xi, held)) {
      held.insert(held.end(), blocked.begin(), blocked.end());
      definite = factor.Factorize(H, held, inv_tau) && factor.positive_definite();
      if (definite) xi = -factor.ToTangent(factor.SolveScaled(g));
    }
    if (!definite) {
      inv_tau *= 8;
      continue;
    }
    xi *= FractionToBoundary(problem, *x, VecX::Ones(xi.size()), xi);  // slides stop at stops
    const double slope = g.dot(xi);
    const double model = slope + 0.5 * xi.dot(H.selfadjointView<Eigen::Lower>() * xi);
    retraction.Retract(*x, xi, &x_new);
    ClampSlides(problem, &x_new);
    const double rounding = kRoundingRegime * kEps *
                            std::max(std::abs(e), problem.force_scale() * problem.length_scale());
    double e_new = tangent.Gradient(x_new, &g_new);
    ++report->energy_evaluations;
    bool accepted = false;
    double rho = 0;
    if (-slope > rounding) {
      accepted = std::isfinite(e_new) && e_new <= e + kArmijo * std::min(slope, 0.0);
      rho = model < 0 ? (e_new - e) / model : 0;
    } else {
      // The rounding regime: J_0 differences are noise and the trapezoidal rule on the
      // gradients decides, with one more condition: the step must shrink the convergence
      // measure. At its rounding floor no step does, and the flow says so instead of taking
      // noise steps until a cap.
      const double de = 0.5 * (slope + g_new.dot(xi));
      accepted = std::isfinite(de) && g_new.allFinite() && de < 0 && de <= kArmijo * slope;
      if (accepted) {
        const double e_trial = tangent.Assemble(x_new, &g_new, &H_new);
        const double r_trial = measure.Measure(x_new, g_new, H_new).residual;
        if (!(r_trial < residual)) {
          AtFloor("the measure stays at its rounding floor, residual", residual, report);
          break;
        }
        retraction.AddCurvature(x_new, g_new, &H_new);
        e_new = std::isfinite(e_trial) ? e + de : e_trial;
        ++iteration;
        x->swap(x_new);
        e = e_new;
        std::swap(g, g_new);
        std::swap(H, H_new);
        residual = r_trial;
        inv_tau *= 0.125;
        const double cap = inverse_step_cap(ActiveStops(problem, *x, g));
        if (cap > 0) inv_tau = std::min(inv_tau, cap);
        record(iteration);
        continue;
      }
    }
    if (!accepted) {
      inv_tau *= 8;
      continue;
    }
    inv_tau *= rho > 0.75 ? 0.125 : rho > 0.25 ? 0.5 : 2.0;
    ++iteration;
    x->swap(x_new);
    e = tangent.Assemble(*x, &g, &H);
    const double cap = inverse_step_cap(ActiveStops(problem, *x, g));
    if (cap > 0) inv_tau = std::min(inv_tau, cap);
    residual = measure.Measure(*x, g, H).residual;
    retraction.AddCurvature(*x, g, &H);
    record(iteration);
  }
  report->iterations = iteration;
  report->gradient_evaluations += tangent.num_gradient_evaluations;
}

}  // namespace jb
