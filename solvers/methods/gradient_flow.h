// SPDX-License-Identifier: MIT
// gradient-flow-l2 and gradient-flow-h1: the gradient flow x' = -grad_G J_0(x) of J_0 (29) on
// the configuration manifold K, for the lumped L^2 metric or the H^1 metric of the report's
// norm (24) (solvers/methods/flow_metric.h; `metric: stiffness` selects the stiffness-weighted
// H^1 metric of gradient-flow-h1). Two integrators: linearly implicit steps (the default,
// solvers/methods/implicit_flow.h) and explicit Barzilai-Borwein/Armijo steps
// (`integrator: explicit`, solvers/methods/explicit_flow.h). Both decrease J_0 at every accepted
// step, so they find stable equilibria.
#pragma once

#include "solvers/methods/explicit_flow.h"
#include "solvers/solver.h"

namespace jb {

class GradientFlowSolver : public Solver {
 public:
  explicit GradientFlowSolver(FlowMetric metric, GradientFlowSettings settings = {})
      : metric_(metric), settings_(std::move(settings)) {}
  std::string Name() const override {
    return metric_ == FlowMetric::kL2 ? "gradient-flow-l2" : "gradient-flow-h1";
  }
  std::string Description() const override {
    return metric_ == FlowMetric::kL2
               ? "gradient flow on the manifold, lumped L2 metric; linearly implicit steps "
                 "(--integrator explicit: BB/Armijo steps, which grow like N^2)"
               : "gradient flow on the manifold, H1 (Sobolev) metric (24) or --metric stiffness; "
                 "linearly implicit steps (--integrator explicit: BB/Armijo steps)";
  }
  // The defaults are the implicit integrator's. The explicit one takes 1e3..1e6 steps of a few
  // microseconds per element; its l2 count grows like N^2, hence its short time cap.
  SolverCaps Caps() const override { return {5000, 600}; }
  SolverCaps CapsFor(const SolverOptions& options) const override {
    if (options.Choice("integrator") != "explicit") return Caps();
    return metric_ == FlowMetric::kL2 ? SolverCaps{2000000, 8} : SolverCaps{200000, 120};
  }
  // integrator (both), metric (gradient-flow-h1).
  std::vector<OptionSpec> OptionSpecs() const override;

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;

  FlowMetric metric_;
  GradientFlowSettings settings_;
};

}  // namespace jb
