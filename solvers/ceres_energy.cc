// SPDX-License-Identifier: MIT
#include "solvers/ceres_energy.h"

#include <stdexcept>

#include "models/terms.h"
#include "solvers/ceres_common.h"
#include "solvers/residual.h"

namespace jb {
namespace {

// Sets constant every slide at its stop whose energy gradient pushes it outward; true if any.
bool HoldSlidesAtStops(const Problem& problem, const EnergyModel& energy, VecX* x,
                       ceres::Problem* cp) {
  VecX g;
  energy.Gradient(*x, &g);
  bool changed = false;
  for (const Block& b : problem.blocks()) {
    double* p = x->data() + b.offset;
    if (!AtBound(b, *p) || cp->IsParameterBlockConstant(p)) continue;
    const double gi = g[b.tangent_offset];
    if ((*p > 0 && gi < 0) || (*p < 0 && gi > 0)) {
      *p = *p > 0 ? b.upper : b.lower;
      cp->SetParameterBlockConstant(p);
      changed = true;
    }
  }
  return changed;
}

}  // namespace

void CeresEnergySolver::DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
                                Report* report) const {
  std::string why;
  if (!HasSquaresForm(problem, &why)) {
    report->status = SolverStatus::kInvalidInput;
    report->message = "ceres-energy: " + why;
    return;
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  ceres::QuaternionManifold quaternion;
  AddParameterBlocks(problem, x, &quaternion, &cp);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (size_t t = 0; t < problem.terms().size(); ++t) {
    auto cost = MakeSquaresCost(problem, problem.terms()[t]);
    if (!cost) continue;
    cp.AddResidualBlock(cost.get(), nullptr, TermBlockPointers(problem, static_cast<int>(t), x));
    costs.push_back(std::move(cost));
  }
  EnergyModel energy(problem);
  ResidualCallback callback(energy, x, options, report);
  ceres::Solver::Options co = CeresOptions(problem, options);
  co.callbacks.push_back(&callback);
  // Active set for the stops (33): Ceres projects steps onto the bounds, which stalls once a
  // slide presses on its stop. A slide found at its bound with an outward gradient is held
  // there and the solve resumed; the shared residual is the KKT residual, so the result is
  // checked as a whole either way.
  int iterations = 0;
  for (int pass = 0; pass <= problem.num_joints(); ++pass) {
    ceres::Solver::Summary summary;
    ceres::Solve(co, &cp, &summary);
    FillFromCeresSummary(summary, report);
    iterations += report->iterations;
    if (report->converged() || !HoldSlidesAtStops(problem, energy, x, &cp)) break;
  }
  report->iterations = iterations;
  report->gradient_evaluations += energy.num_gradient_evaluations;
}

}  // namespace jb
