// SPDX-License-Identifier: MIT
// The first solve of a solver in a process runs its code cold: instructions not yet in any
// cache or page table, heap pages touched for the first time. On a one-element roll-up that is
// most of the solve, spread over the whole code path rather than one lazy initialisation
// (docs/performance.md, "The first solve in a process"). So that wall_seconds means the
// solve's own time, Solver::Solve first solves, once per solver name and kinematics and
// process, a one-element cantilever under an end moment with the same options (quiet, no
// trajectory, capped at 50 ms), by a fresh instance of the solver from the registry (so that
// no observer or setting of the caller's instance sees another problem; a solver not
// registered under its name is not warmed), and reports that warm-up's time apart, as
// Report::setup_seconds (0 on every later solve).
#pragma once

#include "models/problem.h"
#include "solvers/solver_options.h"

namespace jb {

class Solver;

// Runs the warm-up of the header if `solver` has not run it for `like`'s kinematics in this
// process; returns its wall time in seconds (0 if it had). Thread-safe.
double WarmUpOnce(const Solver& solver, const Problem& like, const SolverOptions& options);

}  // namespace jb
