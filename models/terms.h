// SPDX-License-Identifier: MIT
// Ceres cost functions of the energy terms of an assembled problem, in two forms built from the
// same templated mechanics (models/element.h, models/joints/):
//   * the potential form: one residual, the term's contribution to J_0 (its Jacobian row is the
//     term's gradient); used by EnergyModel for every solver's gradient. The energy alone is
//     the same functors on doubles, without cost functions (TermPotential, ChainPotential);
//   * the sum-of-squares form of docs/design.md: term = 1/2 |residuals|^2 + constant; used by
//     the ceres-energy solver.
// Interior elements use fixed-size automatic differentiation; the few terms that involve the
// support or a joint use dynamic automatic differentiation.
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <string>

#include "models/problem.h"

namespace jb {

std::unique_ptr<ceres::CostFunction> MakePotentialCost(const Problem& problem, const Term& term);

// The term's potential at x, the same numbers as MakePotentialCost's residual (the same functor
// on doubles), without building a cost function: an energy-only pass needs no per-term object.
double TermPotential(const Problem& problem, const Term& term, const VecX& x);
// The sum of every term's potential at x, in term order: the chain's J_0 before the reference
// offset (EnergyModel::RawEnergy, TangentModel::Energy). Four consecutive interior elements
// that can share the lanes of models/lanes.h go through ElementPotential4, the others through
// TermPotential: each term's value to rounding (1e-15 relative), not bit for bit its cost
// function's.
double ChainPotential(const Problem& problem, const VecX& x);

// The inputs of the four-lane element kernels (ElementHessian4, ElementPotential4): the data and
// nodes' values of terms t .. t + 3 at x.
struct FourElements {
  const ElementData* d[4];
  const double *r0[4], *q0[4], *r1[4], *q1[4];
};
// False unless terms t .. t + 3 are a lane group (Problem::lane_group).
bool GatherFourElements(const Problem& problem, const VecX& x, size_t t, FourElements* out);

// nullptr when the term has no squares (a support that transmits no moment about its axis);
// throws std::invalid_argument with the reason when the term is not a sum of squares.
std::unique_ptr<ceres::CostFunction> MakeSquaresCost(const Problem& problem, const Term& term);

// The constant c_t of term = 1/2 |residuals|^2 + c_t.
double SquaresConstant(const Problem& problem, const Term& term);

// Whether every term of the problem has a sum-of-squares form; `why` names the first that has
// not.
bool HasSquaresForm(const Problem& problem, std::string* why);

}  // namespace jb
