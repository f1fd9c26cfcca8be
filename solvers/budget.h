// SPDX-License-Identifier: MIT
// Why an iterative loop stops, and the one check of its iteration cap, time cap and cancel
// request (solvers/cancel.h). Every solver loop asks its Budget before each iteration; a solve
// made of phases (ceres-equilibrium: trust region, Newton, Ceres) passes one Budget through
// them, so the caps bound the whole solve and not each phase.
#pragma once

#include <chrono>

#include "solvers/solver.h"

namespace jb {

enum class StopReason {
  kNone,                  // not stopped
  kConverged,             // the convergence measure is below the tolerance
  kHandoff,               // a phase's own target reached (newton-rtr's start of ceres-equilibrium)
  kMaxIterations,         // the iteration cap
  kMaxTime,               // the time cap
  kInterrupted,           // a cancel request
  kNonFinite,             // the gradient, the residual or a step is not finite
  kSingularTangent,       // the tangent stiffness could not be factored
  kTrustRegionCollapsed,  // the trust radius fell below 1e-15
  kWatchdog,              // no decrease of the measure for a fixed number of steps
  kRoundingFloor,         // no decrease, all steps below the rounding of the iterate
  kNoDescent,             // the energy cannot be decreased further at double precision
};

// The text of a stop reason ("max_iterations", "trust region collapsed", ...), as reports print it.
const char* ToString(StopReason reason);
// The solver status of a stop reason: converged, max_iterations, max_time and interrupted map
// to themselves, every other reason to kFailed (kNone and kHandoff too: the loop did not finish).
SolverStatus ToStatus(StopReason reason);

class Budget {
 public:
  // The caps of `options` (already resolved: SolverOptions 0 = the solver's defaults is done by
  // Solver::Solve); the clock starts now.
  explicit Budget(const SolverOptions& options)
      : Budget(options.max_iterations, options.max_seconds) {}
  Budget(int max_iterations, double max_seconds)
      : max_iterations_(max_iterations),
        max_seconds_(max_seconds),
        start_(std::chrono::steady_clock::now()) {}

  // kMaxIterations when `iterations` (done so far in the whole solve) has reached the cap,
  // kMaxTime when the time has, kInterrupted on a cancel request, kNone otherwise.
  StopReason Check(int iterations) const;
  // Check, with the solver status of a cap written into *report: true when the loop must stop.
  bool Stop(int iterations, Report* report) const;
  double seconds() const;
  // What remains for a nested solver with caps of its own (Ceres): never negative.
  double seconds_left() const;
  int iterations_left(int iterations) const;
  int max_iterations() const { return max_iterations_; }

 private:
  int max_iterations_;
  double max_seconds_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace jb
