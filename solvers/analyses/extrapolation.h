// SPDX-License-Identifier: MIT
// Richardson extrapolation of a solve (docs/design.md, `solve --extrapolate`,
// `--extrapolate-levels 3`), wrapping any solver. The midpoint rule's error in a smooth
// solution expands in even powers of h, x_N = x + C h^2 + D h^4 + O(h^6), so from the
// solutions at N, 2N (and 4N) elements per beam
//   two levels:   x = (4 x_2N - x_N) / 3                   = x + O(h^4),
//   three levels: x = (64 x_4N - 20 x_2N + x_N) / 45       = x + O(h^6)
// (RichardsonWeights: the combination that cancels h^2, ..., h^(2(L-1)) and keeps x). The error
// estimate is the distance from the combination of one level fewer on the finest meshes:
//   two levels:   max |x_2N - x_N| / 3                     (~ the error of x_2N itself),
//   three levels: max |4 x_4N - 5 x_2N + x_N| / 45         (~ the error of the two-level x),
// an upper bound of the extrapolated value's error in the asymptotic range, over the quantities
// extrapolated: tip positions / L, the entries of the tip directors, joint angles (rad) and
// slides / L. Directors are extrapolated entrywise and re-orthonormalised (the nearest rotation,
// the polar factor of the SVD). Each finer solve starts from the coarser solution prolonged to
// its mesh (ProlongToRefinedMesh), so it takes a few Newton steps.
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
  int levels = 2;
  std::vector<Report> reports;  // the solves at N, 2N (, 4N): coarsest first
  std::vector<VecX> states;     // their solutions
  Scene finest_scene;           // the scene of the last solve (every count times 2^(levels-1))
  std::vector<ExtrapolatedBeam> beams;
  std::vector<ExtrapolatedJoint> joints;
  double error_estimate = 0;
  double wall_seconds = 0;  // every solve and prolongation
  const Report& coarse() const { return reports.front(); }
  const Report& fine() const { return reports.back(); }  // the finest
  const VecX& x_fine() const { return states.back(); }
  bool converged() const;
  // The finest solve's report with the counts and times of every level; its status is the
  // first level's that did not converge, else converged; wall_seconds is the total.
  Report Total() const;
};

// The Richardson weights of `levels` solutions at h, h/2, ..., coarsest first: sum w_i = 1 and
// sum w_i (h_i / h)^(2k) = 0 for k = 1 ... levels - 1 ({-1/3, 4/3}; {1/45, -20/45, 64/45}).
// Throws std::invalid_argument outside 2 ... 3 (the interpolation of ExtrapolateState keeps
// order 2L for L <= 3 only).
std::vector<double> RichardsonWeights(int levels);
// sum w_i values_i with the weights of values.size() levels.
double RichardsonCombine(const std::vector<double>& values);

// The scene with every beam's element count doubled (after AssemblyOptions::elements_override).
Scene RefinedScene(const Scene& scene, int elements_override);

// A point of the fine problem (every element of `coarse` halved) from a point of the coarse
// one: nodes 2k take the coarse node k, nodes 2k + 1 the cubic Hermite midpoint of their
// neighbours' positions (tangents d3 times the chord length) and the normalised mean of their
// quaternions; joint coordinates and the support angle are copied.
VecX ProlongToRefinedMesh(const Problem& coarse, const VecX& x_coarse, const Problem& fine);

// The whole extrapolated state on the finest mesh of `meshes` (coarsest first, each one's
// elements halved in the next): at the nodes every mesh shares (finest node 2^(L-1) k = coarsest
// node k) positions sum w_i r_i and rotations the nearest rotation to sum w_i R_i
// (RichardsonWeights); at the finest nodes between them the finest values plus the correction
// interpolated from the shared nodes, linearly for two levels and by the cubic through the four
// nearest shared nodes for three (an O(h^(2L-2)) interpolation of an O(h^2) correction, so the
// state keeps the order 2L; with only 1 or 2 coarsest elements per beam the polynomial is linear
// or quadratic, and the nodes between the shared ones are then of a lower order: the tips and
// the shared nodes are not); joint coordinates and the support angle extrapolated. Any case's
// error measure can then be taken on it.
VecX ExtrapolateState(const std::vector<const Problem*>& meshes, const std::vector<VecX>& states);
// Two levels, coarse (N) and fine (2N).
VecX ExtrapolateState(const Problem& coarse, const VecX& x_coarse, const Problem& fine,
                      const VecX& x_fine);

// Solves `scene` at N (the scene's counts, or options.elements_override), 2N (and 4N for
// levels = 3) with the same solver and options, and extrapolates. The N solve starts from
// `start(problem)` when given (a branch selector, e.g. a buckled mode shape), else from the
// reference state.
ExtrapolationResult SolveExtrapolated(const Scene& scene, const AssemblyOptions& options,
                                      const Solver& solver, const SolverOptions& solver_options,
                                      const std::function<VecX(const Problem&)>& start = nullptr,
                                      int levels = 2);

}  // namespace jb
