// SPDX-License-Identifier: MIT
// The linearly implicit integrator of the gradient flows, their default:
//
//   x_{k+1} = P( Retract(x_k, xi_k) ),   (G / tau_k + K(x_k)) xi_k = -dJ_0(x_k),
//
// the linearly implicit (Rosenbrock-Euler) step of x' = -grad_G J_0(x) with the exact tangent
// K of models/tangent_model.h as the Jacobian of the flow field, G the flow's metric as a
// sparse matrix on the tangent pattern and P the projection of the slides onto their stops.
// Why: the flow is stiff (its eigenvalues spread over (EA/EI)(L/h)^2), so an explicit step is
// held to the stiffest mode and takes 1e4..1e6 steps on the example scenes (the `explicit`
// integrator, solvers/methods/explicit_flow.h); the implicit step is unconditionally stable on the
// stiff modes and follows the flow on the soft ones, where G / tau dominates.
//
// Step control: a step is accepted iff it decreases the energy (Armijo, c1 = 1e-4, on the step
// taken; below the rounding of J_0 the trapezoidal rule on the gradients, as the explicit
// flow), so J_0 decreases monotonically over the accepted iterates. With rho the ratio of the
// actual to the quadratic model's decrease, tau grows 8x (rho > 0.75), 2x (rho > 0.25) or
// halves; a rejected step, or a matrix G / tau + K that is not positive definite on the free
// coordinates (its inertia, from the LDL^T), divides tau by 8. As tau -> infinity the step is
// Newton's, so the tail converges quadratically. The first tau makes the step about 0.1 long
// in the metric, tau = 0.1 / |dJ_0|_{G^-1}.
// Slides on a stop that the energy pushes outward are held (the KKT rule of the measure);
// slides that would cross a stop within a step are clamped to it.
// Stopping: the convergence measure (solvers/measure/convergence.h) after every accepted step;
// the Budget's caps (solvers/budget.h).
#pragma once

#include <functional>

#include "models/tangent_model.h"
#include "solvers/solver.h"

namespace jb {

// Runs the integrator from *x with metric G (tangent coordinates, lower triangle on the
// TangentModel pattern, positive definite on the free coordinates). `observer`, if set, is
// called with the start point (iteration 0) and every accepted iterate.
void RunImplicitFlow(const Problem& problem, const SparseMatrix& G, const SolverOptions& options,
                     const std::function<void(int, const VecX&)>& observer, VecX* x,
                     Report* report);

}  // namespace jb
