// SPDX-License-Identifier: MIT
// Buckling analysis wrapping any solver (docs/design.md `jointbench critical`): the critical
// load factor lambda_cr of the scene's load pattern, the first lambda > 0 at which the smallest
// eigenvalue mu(lambda) of the reduced Hessian at the equilibrium under lambda * loads crosses
// zero, and the buckling mode (its eigenvector).
//
// Algorithm: (1) the linearised estimate from H(0) and dH/dlambda at a small load (power
// iteration on H0^-1 (-H1)); (2) march lambda from 0 towards the estimate, warm-starting each
// equilibrium (Newton on the exact tangent to its rounding floor: H depends on lambda only
// through the stress of x(lambda)), until the inertia changes; (3) refine the bracket by the
// Illinois (regula falsi) method on mu(lambda).
// Linear algebra: the exact sparse tangent (models/tangent_model.h), its LDL^T in the scaled
// coordinates of solvers/linalg/stiffness_factor.h (a congruence: the same inertia and the same
// crossing); the number of negative pivots is the number of negative eigenvalues (Sylvester's
// law of inertia, the Sturm-sequence check of finite element codes); mu is the eigenvalue
// nearest 0, 1 / (v . H^-1 v) by inverse iteration on the factored matrix (warm-started from the
// previous mode), whose iterate is the mode. About linear in N (bench/micro/
// buckling_benchmark.cc).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

struct BucklingOptions {
  int elements_override = 0;
  double relative_tolerance = 1e-10;  // on lambda_cr
  int max_evaluations = 60;           // equilibrium solves + eigen-decompositions
  double lambda_max = 1e6;            // give up beyond this load factor
};

struct BucklingResult {
  bool found = false;
  std::string message;
  double lambda_cr = 0;
  double linear_estimate = 0;
  double smallest_eigenvalue = 0;  // at lambda_cr
  int evaluations = 0;
  int solver_iterations = 0;
  VecX mode_tangent;  // tangent vector (models/problem.h), unit max-norm
  VecX x_cr;          // the equilibrium at lambda_cr
};

// The linearised estimate alone, with its mode (used as the imperfection of `jointbench path`).
struct LinearBuckling {
  bool ok = false;
  double lambda = 0;
  VecX mode_tangent;  // unit max-norm
};
LinearBuckling EstimateLinearBuckling(const Scene& scene, const Solver& solver,
                                      const SolverOptions& solver_options,
                                      const BucklingOptions& options);

BucklingResult FindCriticalLoad(const Scene& scene, const Solver& solver,
                                const SolverOptions& solver_options,
                                const BucklingOptions& options);

nlohmann::json BucklingToJson(const Scene& scene, const BucklingOptions& options,
                              const BucklingResult& result);

}  // namespace jb
