// SPDX-License-Identifier: MIT
// The explicit integrator of the gradient flows (`integrator: explicit`): steps with the
// retraction of models/energy_model.h,
//   x_{k+1} = P( Retract(x_k, -tau_k G^{-1} dJ_0(x_k)) ),
// G the flow's metric (solvers/methods/flow_metric.h), P the projection of the slides onto their
// stops [-B, B] (33), and adaptive step control that accepts a step only if it decreases the
// energy, so that J_0 never increases over the accepted iterates:
//   projected Armijo (Bertsekas): J_0(x_new) - J_0(x) <= c1 <dJ_0, xi>, c1 = 1e-4, xi the
//     tangent step actually taken (= -tau G^{-1} dJ_0 when no slide reaches its stop);
//   below rounding (|<dJ_0, xi>| < 1024 eps max(|J_0|, F_s L)) two evaluations of J_0 differ
//     by noise, and a strict-decrease test on them stalls. There the difference is the
//     trapezoidal rule 1/2 <dJ_0(x) + dJ_0(x_new), xi> along the retraction (Hager and Zhang's
//     approximate Armijo condition), which must be negative and satisfy the same inequality;
//     the energy of the new iterate is continued as J_0(x) plus that difference (the value
//     Report::energy_trajectory records; it agrees with J_0 to its rounding).
// After an accepted step the next trial tau doubles, or is the Barzilai-Borwein step: BB1 =
// <s, G s> / <s, y> and BB2 = <s, y> / <y, G^{-1} y> alternately (Dai-Fletcher; the doubled
// tau when <s, y> <= 0), capped so that a step is at most one unit long in the metric,
// tau <= 1 / |dJ_0|_{G^{-1}}; a rejected step is retried with tau / 4. The first trial step is
// 0.1 long in the metric.
// Slides on a stop that the energy pushes outward are held (their component of dJ_0 is dropped
// and they leave the change of coordinates); a slide that reaches its stop within a step is
// clamped, the downstream chain following it (the step is built in the relative coordinates).
//
// Stopping: the convergence measure (solvers/measure/convergence.h) <= tolerance, taken every
// 100 accepted steps (every step when a trajectory is recorded) and whenever no step decreases
// the energy (kConverged); the Budget's caps (solvers/budget.h); a step that can no longer
// change x at double precision without increasing the energy (kFailed, with the residual
// reached in the message).
#pragma once

#include <functional>

#include "solvers/methods/flow_metric.h"
#include "solvers/solver.h"

namespace jb {

// Settings of one solver instance (not of a solve): what is specific to the gradient flows and
// not part of the shared SolverOptions.
struct GradientFlowSettings {
  bool barzilai_borwein = true;  // alternating BB1/BB2 trial steps (see the header comment)
  // Test hook: called with the initial point (iteration 0) and every accepted iterate.
  std::function<void(int iteration, const VecX& x)> observer;
};

// Runs the integrator from *x with the metric `metric`.
void RunExplicitFlow(const Problem& problem, FlowMetric metric, const SolverOptions& options,
                     const GradientFlowSettings& settings, VecX* x, Report* report);

}  // namespace jb
