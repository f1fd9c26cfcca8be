// SPDX-License-Identifier: MIT
// The dimensionless tangent coordinates of the solvers: xi_hat = S^-1 xi with S = L (the chain
// length, Problem::length_scale()) for positions and slides and 1 for rotations and angles, so
// that a step or a correction reads "positions / L, rotations in rad", and the weights of a
// mesh-independent norm of such vectors.
#pragma once

#include "models/problem.h"

namespace jb {

// S, per tangent index.
VecX TangentScale(const Problem& problem);
// Weights of a mesh-independent norm of dimensionless tangent vectors, |p|^2 = sum w_i p_i^2:
// h / L for the node coordinates of a beam (a discrete integral of |p|^2 ds / L), 1 for joint
// and support coordinates.
VecX MeshWeights(const Problem& problem);

}  // namespace jb
