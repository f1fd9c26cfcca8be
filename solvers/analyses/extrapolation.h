// SPDX-License-Identifier: MIT
// Richardson extrapolation of a solve (docs/design.md, `solve --extrapolate`), wrapping any
// solver. The midpoint rule's error in a smooth solution expands in even powers of h,
// x_N = x + C h^2 + O(h^4), so from the solutions at N and 2N elements per beam
//   x_extrapolated = (4 x_2N - x_N) / 3 = x + O(h^4),
//   error_estimate = max |x_2N - x_N| / 3   (~ C (h/2)^2: the error of x_2N itself),
// over the quantities extrapolated: tip positions / L, the entries of the tip directors, joint
// angles (rad) and slides / L. Directors are extrapolated entrywise and re-orthonormalised
// (the nearest rotation, the polar factor of the SVD). The 2N solve starts from the N
// solution prolonged to the fine mesh (ProlongToRefinedMesh), so it takes a few Newton steps.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "models/problem.h"
#include "solvers/solver.h"

namespace jb {

struct ExtrapolatedBeam {
  std::string id;
  Vec3 tip_position = Vec3::Zero();
  Mat3 tip_directors = Mat3::Identity();  // columns d1, d2, d3 (spatial)
};
struct ExtrapolatedJoint {
  double angle = 0, slide = 0;     // the values named angle and slide (0 when absent)
  std::vector<NamedValue> values;  // every named state value (JointModel::State)
};

struct ExtrapolationResult {
  Report coarse, fine;  // the solves at N and 2N
  VecX x_coarse, x_fine;
  std::vector<ExtrapolatedBeam> beams;
  std::vector<ExtrapolatedJoint> joints;
  double error_estimate = 0;
  double wall_seconds = 0;  // both solves and the prolongation
  bool converged() const { return coarse.converged() && fine.converged(); }
};

// The scene with every beam's element count doubled (after AssemblyOptions::elements_override).
Scene RefinedScene(const Scene& scene, int elements_override);

// A point of the fine problem (every element of `coarse` halved) from a point of the coarse
// one: nodes 2k take the coarse node k, nodes 2k + 1 the cubic Hermite midpoint of their
// neighbours' positions (tangents d3 times the chord length) and the normalised mean of their
// quaternions; joint coordinates and the support angle are copied.
VecX ProlongToRefinedMesh(const Problem& coarse, const VecX& x_coarse, const Problem& fine);

// The whole extrapolated state on the fine mesh: at the nodes the two meshes share (fine node
// 2k = coarse node k) positions (4 r_2N - r_N) / 3 and rotations the nearest rotation to
// (4 R_2N - R_N) / 3; at the fine nodes between them the 2N values plus the mean of their
// neighbours' corrections (an O(h^4) interpolation of an O(h^2) correction); joint coordinates
// and the support angle extrapolated. Any case's error measure can then be taken on it.
VecX ExtrapolateState(const Problem& coarse, const VecX& x_coarse, const Problem& fine,
                      const VecX& x_fine);

// Solves `scene` at N (the scene's counts, or options.elements_override) and at 2N with the
// same solver and options, and extrapolates. The N solve starts from `start(problem)` when
// given (a branch selector, e.g. a buckled mode shape), else from the reference state.
ExtrapolationResult SolveExtrapolated(const Scene& scene, const AssemblyOptions& options,
                                      const Solver& solver, const SolverOptions& solver_options,
                                      const std::function<VecX(const Problem&)>& start = nullptr);

}  // namespace jb
