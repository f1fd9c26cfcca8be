// SPDX-License-Identifier: MIT
// The reduced Hessian of J_0 on the tangent space of K (DESIGN.md §3, buckling): central
// differences of the analytic gradient (models/energy_model.h) along the tangent basis, with
// the retraction. The tangent coordinates are global (spatial rotation vectors), so at an
// equilibrium this is the Riemannian Hessian; it is symmetrised. Slides resting on a stop are
// removed (the tangent cone's face). Dense: meant for buckling analyses up to a few thousand
// unknowns.
#pragma once

#include <vector>

#include "models/energy_model.h"

namespace jb {

struct ReducedHessian {
  Eigen::MatrixXd H;       // over the free tangent coordinates
  std::vector<int> index;  // free coordinate i is tangent coordinate index[i]
};

ReducedHessian ComputeReducedHessian(const EnergyModel& energy, const VecX& x,
                                     double step = 1e-5);  // rad; times the chain length for lengths

}  // namespace jb
