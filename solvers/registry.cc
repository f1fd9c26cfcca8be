// SPDX-License-Identifier: MIT
// The solver registry: one line per solver.
#include "solvers/methods/ceres_energy.h"
#include "solvers/methods/ceres_equilibrium.h"
#include "solvers/methods/gradient_flow.h"
#include "solvers/methods/newton_rtr.h"

namespace jb {

std::vector<std::string> SolverNames() {
  return {"ceres-energy", "ceres-equilibrium", "gradient-flow-l2", "gradient-flow-h1",
          "newton-rtr"};
}

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  if (name == "ceres-energy") return std::make_unique<CeresEnergySolver>();
  if (name == "ceres-equilibrium") return std::make_unique<CeresEquilibriumSolver>();
  if (name == "gradient-flow-l2") return std::make_unique<GradientFlowSolver>(FlowMetric::kL2);
  if (name == "gradient-flow-h1") return std::make_unique<GradientFlowSolver>(FlowMetric::kH1);
  if (name == "newton-rtr") return std::make_unique<NewtonRtrSolver>();
  return nullptr;
}

}  // namespace jb
