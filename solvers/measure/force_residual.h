// SPDX-License-Identifier: MIT
// The force residual: the largest dimensionless nodal imbalance of the discrete weak form [P]
// (Theoreme 4.1), max over nodes and joint coordinates of
//   |force imbalance| / F_s,   |moment imbalance| / (F_s L),
// with F_s = Problem::force_scale() (the sum of the applied load magnitudes) and L the chain
// length. A slide on its stop contributes only the part of its imbalance that would pull it
// off the stop (the projected gradient, a KKT residual). Reported as `force_residual` beside
// the convergence measure (solvers/measure/convergence.h), which is what certifies a state: a
// force imbalance is resolved only to eps times the stiffness EA L / h.
#pragma once

#include "models/energy_model.h"

namespace jb {

double ForceResidual(const Problem& problem, const VecX& x, const VecX& gradient);
double ForceResidual(const EnergyModel& energy, const VecX& x);

}  // namespace jb
