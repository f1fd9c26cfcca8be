// SPDX-License-Identifier: MIT
#include "bench/cases/analytic_case.h"

#include <memory>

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
                                          int elements, int levels) const {
  RichardsonWeights(levels);  // throws on a level count it has no weights for
  std::vector<std::unique_ptr<Problem>> meshes;
  std::vector<VecX> states(1);
  Scene scene = SceneFor(elements);
  CaseOutcome out = SolveInSteps(solver, options, scene, &states[0]);
  if (!out.applicable) return out;
  meshes.push_back(std::make_unique<Problem>(scene));
  std::vector<Report> reports = {out.report};
  for (int i = 1; i < levels; ++i) {
    scene = RefinedScene(scene, 0);
    meshes.push_back(std::make_unique<Problem>(scene));
    states.push_back(ProlongToRefinedMesh(*meshes[i - 1], states[i - 1], *meshes[i]));
    reports.push_back(solver.Solve(*meshes[i], options, &states[i]));
  }
  out.report = CombineReports(reports);
  std::vector<const Problem*> views;
  for (const auto& m : meshes) views.push_back(m.get());
  out.error = Error(*meshes.back(), ExtrapolateState(views, states));
  out.scene = scene;
  out.x = std::move(states.back());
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
