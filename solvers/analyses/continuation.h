// SPDX-License-Identifier: MIT
// Load stepping (continuation) wrapping any solver (docs/design.md `jointbench path`): the
// equilibria under lambda_k * loads, lambda_k = k lambda / K, each warm-started from the last,
// with an optional load imperfection: dead nodal forces along the linearised buckling mode's
// displacements, of total size `imperfection` times the load magnitude F_s, scaled by lambda
// with the loads (a perturbed start would decay back to the fundamental path below lambda_cr).
// The path follows its branch, stable or not: the solves run with escape_saddles off
// (solvers/saddle_escape.h), so that a perfect column stays straight and reports where it
// loses stability.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

struct PathOptions {
  double lambda_end = 1.0;
  int steps = 10;
  int elements_override = 0;
  double imperfection = 0;  // size of the buckling-mode load imperfection, relative to F_s
};

struct PathPoint {
  int step = 0;
  double lambda = 0;
  Report report;
  Vec3 tip_W = Vec3::Zero();  // tip of the last beam
  double tip_rotation = 0;    // angle of R_tip R_tip,ref^T, rad
  // Per joint: angle, slide (0 when absent), then its other named state values (a universal
  // joint's angle1, angle2; a spherical joint's rotation_1..3), as PathCsvHeader names them.
  std::vector<double> joint_coordinates;
  VecX x;  // the state, on Problem(scene, {elements_override}) (for shape outputs)
};

// Calls `on_point` after every step (for progress and streaming output); stops at the first
// step that does not converge (that point is still reported).
std::vector<PathPoint> FollowPath(const Scene& scene, const Solver& solver,
                                  const SolverOptions& solver_options, const PathOptions& options,
                                  const std::function<void(const PathPoint&)>& on_point = {});

// CSV header and row of a path point (columns: step, lambda, status, iterations, residual,
// energy, tip_x, tip_y, tip_z, tip_rotation, then joint<k>_angle, joint<k>_slide, then
// negative_eigenvalues and stable (1/0) of the reduced tangent at the point).
std::string PathCsvHeader(const Scene& scene);
std::string PathCsvRow(const PathPoint& p);

}  // namespace jb
