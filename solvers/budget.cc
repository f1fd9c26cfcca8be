// SPDX-License-Identifier: MIT
#include "solvers/budget.h"

#include <algorithm>

#include "solvers/cancel.h"

namespace jb {

const char* ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "running";
    case StopReason::kConverged:
      return "converged";
    case StopReason::kHandoff:
      return "handoff";
    case StopReason::kMaxIterations:
      return "max_iterations";
    case StopReason::kMaxTime:
      return "max_time";
    case StopReason::kInterrupted:
      return "interrupted";
    case StopReason::kNonFinite:
      return "non-finite gradient or residual";
    case StopReason::kSingularTangent:
      return "singular tangent stiffness";
    case StopReason::kTrustRegionCollapsed:
      return "trust region collapsed";
    case StopReason::kWatchdog:
      return "watchdog";
    case StopReason::kRoundingFloor:
      return "rounding floor";
    case StopReason::kNoDescent:
      return "the energy cannot be decreased further";
  }
  return "unknown";
}

SolverStatus ToStatus(StopReason reason) {
  switch (reason) {
    case StopReason::kConverged:
      return SolverStatus::kConverged;
    case StopReason::kMaxIterations:
      return SolverStatus::kMaxIterations;
    case StopReason::kMaxTime:
      return SolverStatus::kMaxTime;
    case StopReason::kInterrupted:
      return SolverStatus::kInterrupted;
    default:
      return SolverStatus::kFailed;
  }
}

StopReason Budget::Check(int iterations) const {
  if (iterations >= max_iterations_) return StopReason::kMaxIterations;
  if (seconds() >= max_seconds_) return StopReason::kMaxTime;
  if (CancelRequested()) return StopReason::kInterrupted;
  return StopReason::kNone;
}

bool Budget::Stop(int iterations, Report* report) const {
  const StopReason cap = Check(iterations);
  if (cap == StopReason::kNone) return false;
  report->status = ToStatus(cap);
  return true;
}

double Budget::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Budget::seconds_left() const { return std::max(0.0, max_seconds_ - seconds()); }

int Budget::iterations_left(int iterations) const {
  return std::max(0, max_iterations_ - iterations);
}

}  // namespace jb
