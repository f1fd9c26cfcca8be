// SPDX-License-Identifier: MIT
#include "bench/cases/analytic_case.h"

#include "solvers/analyses/extrapolation.h"

namespace jb {

CaseOutcome AnalyticCase::SolveInSteps(const Solver& solver, const SolverOptions& options,
                                       const Scene& scene, VecX* x) const {
  const int steps = LoadSteps();
  CaseOutcome out;
  Report earlier;  // the counts of the steps before the last
  for (int k = 1; k <= steps; ++k) {
    Problem problem(scene, {0, double(k) / steps, {}});
    if (k == 1) *x = InitialGuess(problem);
    if (k > 1) earlier.AddCounts(out.report);
    out.report = solver.Solve(problem, options, x);
    if (out.report.status == SolverStatus::kInvalidInput) {
      out.applicable = false;
      return out;
    }
  }
  out.report.AddCounts(earlier);  // the last step's status and state, every step's counts
  return out;
}

CaseOutcome AnalyticCase::Run(const Solver& solver, const SolverOptions& options,
                              int elements) const {
  const Scene scene = SceneFor(elements);
  VecX x;
  CaseOutcome out = SolveInSteps(solver, options, scene, &x);
  if (out.applicable) out.error = Error(Problem(scene), x);
  out.scene = scene;
  out.x = std::move(x);
  return out;
}

CaseOutcome AnalyticCase::RunExtrapolated(const Solver& solver, const SolverOptions& options,
                                          int elements) const {
  const Scene scene = SceneFor(elements);
  VecX x_coarse;
  CaseOutcome out = SolveInSteps(solver, options, scene, &x_coarse);
  if (!out.applicable) return out;
  const Problem coarse(scene), fine(RefinedScene(scene, 0));
  VecX x_fine = ProlongToRefinedMesh(coarse, x_coarse, fine);
  const Report coarse_report = out.report;
  out.report = solver.Solve(fine, options, &x_fine);
  out.report.AddCounts(coarse_report);
  if (!coarse_report.converged()) out.report.status = coarse_report.status;
  out.error = Error(fine, ExtrapolateState(coarse, x_coarse, fine, x_fine));
  out.scene = fine.scene();
  out.x = std::move(x_fine);
  return out;
}

Mat3 ReferenceFrame(const Vec3& direction, const Vec3& normal) {
  return FrameFromDirectionNormal(direction.normalized(), normal.normalized());
}

Vec3 TipPosition(const Problem& problem, const VecX& x, int beam) {
  return NodeFrames(problem, x)[beam].back().r_W;
}

Mat3 TipFrame(const Problem& problem, const VecX& x, int beam) {
  return NodeFrames(problem, x)[beam].back().q.toRotationMatrix();
}

double JointCoordinate(const Problem& problem, const VecX& x, int joint, int k) {
  return x[problem.blocks()[problem.joint_layout(joint).coord_blocks[k]].offset];
}

}  // namespace jb
