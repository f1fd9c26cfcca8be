// SPDX-License-Identifier: MIT
// AnalyticCase: the extension point for a verification case (docs/design.md): a scene it builds
// for a mesh of N elements per beam, its exact solution, and the error measure it reports.
//
// Contract: BuildScene(N) is deterministic; Run(solver, options, N) assembles the scene, solves
// it (from InitialGuess, with LoadSteps() warm-started load steps), and returns the case's own
// error of the solved state (Error) next to the solver's report. ExpectedOrder() is the
// observed order of convergence the discretisation promises for this case (2 for the midpoint
// rule), or 0 when the case is exact at any N (then the error is asserted below 1e-10).
// Adding a case is one file (bench/cases/*_case.cc) and one line in bench/cases/registry.cc.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "models/problem.h"
#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

struct CaseOutcome {
  Report report;
  double error = 0;         // the case's own error measure (dimensionless)
  double signed_error = 0;  // cases with a scalar result (buckling): (value - exact) / exact
  bool applicable = true;   // false when the solver cannot treat this case (report says why)
  // The solved state, for outputs (run --vtk): x on Problem(scene, {elements_override}) (the
  // finest mesh of an extrapolated run).
  Scene scene;
  int elements_override = 0;
  VecX x;
};

class AnalyticCase {
 public:
  virtual ~AnalyticCase() = default;
  virtual std::string Name() const = 0;          // unique, kebab-case: "pure-bending-one-turn"
  virtual std::string Description() const = 0;   // one line, with the closed form cited
  virtual std::string ErrorMeasure() const = 0;  // e.g. "relative tip position error |dr|/L"
  virtual Scene BuildScene(int elements) const = 0;
  virtual double ExpectedOrder() const { return 2.0; }
  // Meshes above this are not run by the harness (e.g. dense eigenproblems of buckling cases).
  virtual int MaxElements() const { return 1 << 30; }
  // Error of a solved state x of the problem assembled from BuildScene.
  virtual double Error(const Problem& problem, const VecX& x) const = 0;
  // The starting point of the solve (default: the reference state).
  virtual VecX InitialGuess(const Problem& problem) const { return problem.x_ref(); }
  // Number of equal load steps from 0 to the full load (default 1: the full load at once).
  virtual int LoadSteps() const { return 1; }
  // Solve and measure; cases that are not equilibria (buckling) override this.
  virtual CaseOutcome Run(const Solver& solver, const SolverOptions& options, int elements) const;
  // Richardson extrapolation (solvers/analyses/extrapolation.h): solve at N (as Run), 2N (and
  // 4N for levels = 3; every element halved, from the prolonged coarser solution, the full load
  // at once), and measure Error on the extrapolated state (ExtrapolateState). The report sums
  // every solve (iterations, evaluations, times); its status is the first that did not converge.
  virtual CaseOutcome RunExtrapolated(const Solver& solver, const SolverOptions& options,
                                      int elements, int levels = 2) const;

  // The kinematics of every scene this case solves (a suite's `kinematics:` key): the case's own
  // (BuildScene's) unless set. SceneFor is BuildScene with it applied; Run uses SceneFor.
  void set_kinematics(Kinematics k) {
    kinematics_ = k;
    has_kinematics_ = true;
  }
  Scene SceneFor(int elements) const {
    Scene s = BuildScene(elements);
    if (has_kinematics_) s.kinematics = kinematics_;
    return s;
  }

 private:
  Kinematics kinematics_ = Kinematics::kMidpoint;
  bool has_kinematics_ = false;
  // Solves `scene` in LoadSteps() warm-started steps from InitialGuess into *x and returns the
  // summed report.
  CaseOutcome SolveInSteps(const Solver& solver, const SolverOptions& options, const Scene& scene,
                           VecX* x) const;
};

// Registry (bench/cases/registry.cc).
std::vector<std::unique_ptr<AnalyticCase>> AllCases();
std::unique_ptr<AnalyticCase> MakeCase(const std::string& name);  // nullptr if unknown
std::vector<std::string> CaseNames();

// Helpers shared by the cases.
// Frame [d1 d2 d3] of a straight first beam along `direction` with `normal` as d1.
Mat3 ReferenceFrame(const Vec3& direction, const Vec3& normal);
// Tip position and frame of beam b of a solved state.
Vec3 TipPosition(const Problem& problem, const VecX& x, int beam);
Mat3 TipFrame(const Problem& problem, const VecX& x, int beam);
// Coordinate k (0: angle or slide first) of joint j.
double JointCoordinate(const Problem& problem, const VecX& x, int joint, int k);

}  // namespace jb
