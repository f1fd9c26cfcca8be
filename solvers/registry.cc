// SPDX-License-Identifier: MIT
// The solver registry: one line per solver.
#include "solvers/ceres_energy.h"
#include "solvers/ceres_equilibrium.h"

namespace jb {

std::vector<std::string> SolverNames() { return {"ceres-energy", "ceres-equilibrium"}; }

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  if (name == "ceres-energy") return std::make_unique<CeresEnergySolver>();
  if (name == "ceres-equilibrium") return std::make_unique<CeresEquilibriumSolver>();
  return nullptr;
}

}  // namespace jb
