// SPDX-License-Identifier: MIT
// The reduced Hessian of J_0 on the tangent space of K (DESIGN.md §3, buckling): the exact
// tangent stiffness (models/tangent_model.h) as a dense matrix, the slides resting on a stop
// removed (the tangent cone's face). The tangent coordinates are global (spatial rotation
// vectors), so at an equilibrium this is the Riemannian Hessian. Dense: for buckling analyses
// up to a few thousand unknowns (the eigen-decomposition is O(n^3)).
#pragma once

#include <vector>

#include "models/problem.h"

namespace jb {

struct ReducedHessian {
  Eigen::MatrixXd H;       // over the free tangent coordinates
  std::vector<int> index;  // free coordinate i is tangent coordinate index[i]
};

ReducedHessian ComputeReducedHessian(const Problem& problem, const VecX& x);

}  // namespace jb
