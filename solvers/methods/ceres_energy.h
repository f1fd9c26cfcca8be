// SPDX-License-Identifier: MIT
// ceres-energy (docs/design.md): Ceres' trust-region minimiser (Levenberg-Marquardt or dogleg)
// on the product manifold R^3 x S^3 x ... of the reduced coordinates, applied to the exact
// sum-of-squares form of J_0 (models/terms.h). Slides carry Ceres box bounds for the stop B.
// Stops when the shared equilibrium residual falls below the tolerance (an iteration callback).
#pragma once

#include "solvers/solver.h"

namespace jb {

class CeresEnergySolver : public Solver {
 public:
  std::string Name() const override { return "ceres-energy"; }
  std::string Description() const override {
    return "Ceres trust region (lm|dogleg) on the manifold, exact sum-of-squares energy";
  }
  std::vector<OptionSpec> OptionSpecs() const override;

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;
};

}  // namespace jb
