// SPDX-License-Identifier: MIT
#include "solvers/methods/gradient_flow.h"

#include "models/tangent_model.h"
#include "solvers/methods/implicit_flow.h"

namespace jb {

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
  RunExplicitFlow(problem, metric, options, settings_, x, report);
}

}  // namespace jb
