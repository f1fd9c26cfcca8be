// SPDX-License-Identifier: MIT
// The solver registry: one line per solver.
#include "solvers/ceres_energy.h"

namespace jb {

std::vector<std::string> SolverNames() { return {"ceres-energy"}; }

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  if (name == "ceres-energy") return std::make_unique<CeresEnergySolver>();
  return nullptr;
}

}  // namespace jb
