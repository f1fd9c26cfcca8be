// SPDX-License-Identifier: MIT
#include "solvers/methods/newton_rtr.h"

#include "solvers/budget.h"
#include "solvers/methods/trust_region.h"

namespace jb {

void NewtonRtrSolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                              Report* report) const {
  const Budget budget(options);
  const TrustRegionResult r = RunTrustRegion(problem, options, {}, budget, 0, x, report);
  report->iterations = r.iterations;
  report->status = ToStatus(r.stop);
  report->message = ToString(r.stop);
}

}  // namespace jb
