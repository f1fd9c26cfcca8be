// SPDX-License-Identifier: MIT
// Leaving an unstable equilibrium: where a solver ends converged at a state whose reduced
// tangent has negative eigenvalues (a saddle of J_0 on K, such as a compressed straight column
// past its critical load, which a descent started from the exact reference state never leaves
// by symmetry), Solver::Solve moves the state along the most negative mode and solves again
// (the common option `escape_saddles`, on by default), so that what every solver reports as
// converged is a stable equilibrium, or its message says why not.
//
// The mode: with H_hat the dimensionless reduced tangent (solvers/linalg/stiffness_factor.h,
// held slides as identity rows), the shift sigma of the first positive definite H_hat + sigma W
// (W the mesh weights) is bracketed by the inertia (doubling, then 30 bisections to 1 %), and
// inverse iteration on H_hat + sigma W converges to the eigenvector of the most negative
// eigenvalue at the rate (mu_1 + sigma) / (mu_2 + sigma). The move: x <- R(x, t S v) with v of
// unit max-norm, t = +-0.05 (positions / L, rotations in rad), the sign of the lower energy,
// halved up to 8 times until the energy falls below that of the saddle.
#pragma once

#include "models/problem.h"
#include "models/types.h"

namespace jb {

// The moved state into *out; false when no direction lowers the energy (then *out is x).
bool MoveOffSaddle(const Problem& problem, const VecX& x, VecX* out);

}  // namespace jb
