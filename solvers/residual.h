// SPDX-License-Identifier: MIT
// The shared equilibrium residual: the largest dimensionless nodal imbalance of the discrete
// weak form [P] (Theoreme 4.1), max over nodes and joint coordinates of
//   |force imbalance| / F_s,   |moment imbalance| / (F_s L),
// with F_s = Problem::force_scale() (sum of the applied load magnitudes) and L the chain
// length. A slide at its stop contributes only the part of its imbalance that would push it off
// the stop (the projected gradient, a KKT residual).
#pragma once

#include "models/energy_model.h"

namespace jb {

double EquilibriumResidual(const Problem& problem, const VecX& x, const VecX& gradient);
double EquilibriumResidual(const EnergyModel& energy, const VecX& x);

// Whether slide coordinate block b is at its bound (within a relative 1e-12 of B).
bool AtBound(const Block& b, double value);

}  // namespace jb
