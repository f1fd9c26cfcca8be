// SPDX-License-Identifier: MIT
// newton-rtr: Riemannian trust-region Newton on J_0 (29) with the exact tangent stiffness and
// inertia-corrected steps; the iteration is solvers/methods/trust_region.h. Energy descent from
// any start, hence stable equilibria; quadratic convergence near a nondegenerate minimum.
#pragma once

#include "solvers/solver.h"

namespace jb {

class NewtonRtrSolver : public Solver {
 public:
  std::string Name() const override { return "newton-rtr"; }
  std::string Description() const override {
    return "Riemannian trust-region Newton, exact sparse tangent stiffness, inertia-corrected "
           "steps (More-Sorensen shifts of the LDL^T)";
  }
  // 5000 steps or 600 s: it takes 5 to 30 on the example scenes (docs/performance.md).
  SolverCaps Caps() const override { return {5000, 600}; }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;
};

}  // namespace jb
