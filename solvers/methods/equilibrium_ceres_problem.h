// SPDX-License-Identifier: MIT
// The Ceres adapter of ceres-equilibrium: the square system of solvers/methods/weak_form_rows.h
// as a ceres::Problem. Ceres sums the squared norms of residual blocks, so a row must be the
// nodal SUM of the terms touching the block: the rows are assembled ONCE per evaluation point
// (a ceres::EvaluationCallback), and one CostFunction per unknown block copies its rows, so that
// Ceres keeps the block-sparse structure of the stiffness. Slides carry Ceres box bounds.
#pragma once

#include <ceres/problem.h>

#include <memory>

#include "models/problem.h"

namespace jb {

// The ceres::Problem of the equilibrium form on the parameter vector *x (which must outlive it
// and which Ceres updates): parameter blocks as ceres-energy (AddParameterBlocks), one residual
// block per unknown block in the order of Problem::blocks(), so that rows and columns of its
// Jacobian follow the tangent offsets (Ceres' quaternion columns are d = omega / 2).
class EquilibriumCeresProblem {
 public:
  EquilibriumCeresProblem(const Problem& problem, VecX* x);
  ~EquilibriumCeresProblem();
  EquilibriumCeresProblem(const EquilibriumCeresProblem&) = delete;
  EquilibriumCeresProblem& operator=(const EquilibriumCeresProblem&) = delete;

  ceres::Problem& ceres_problem();
  // Holds slide block b constant at its value (a stop) and zeroes its row, or releases it.
  void Hold(int block);
  void Release(int block);
  bool IsHeld(int block) const;
  // Assemblies of the system: residual only, and residual with the tangent stiffness.
  long num_residual_assemblies() const;
  long num_jacobian_assemblies() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jb
