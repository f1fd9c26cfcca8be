// SPDX-License-Identifier: MIT
#include "solvers/methods/gradient_flow.h"

#include "models/tangent_model.h"
#include "solvers/methods/implicit_flow.h"

namespace jb {

std::vector<OptionSpec> GradientFlowSolver::OptionSpecs() const {
  std::vector<OptionSpec> specs = {
      OptionSpec::Choice(
          "integrator", "implicit", {"implicit", "explicit"},
          "linearly implicit Euler steps, or explicit Barzilai-Borwein/Armijo "
          "steps (default caps 2000000 iterations, 8 s for l2; 200000, 120 s for h1)")
          .Labelled(),
  };
  if (metric_ == FlowMetric::kH1)
    specs.push_back(OptionSpec::Choice("metric", "report", {"report", "stiffness"},
                                       "the H1 metric: the report's norm (24), or the scene's "
                                       "reference stiffness")
                        .Labelled());
  return specs;
}

void GradientFlowSolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                                 Report* report) const {
  FlowMetric metric = metric_;
  if (metric_ == FlowMetric::kH1 && options.Choice("metric") == "stiffness")
    metric = FlowMetric::kStiffness;
  if (options.Choice("integrator") == "implicit") {
    const FlowMetricWorkspace workspace(problem, metric);
    RunImplicitFlow(problem, workspace.Matrix(TangentModel(problem).pattern()), options,
                    settings_.observer, x, report);
    return;
  }
  RunExplicitFlow(problem, metric, options, settings_, x, report);
}

}  // namespace jb
