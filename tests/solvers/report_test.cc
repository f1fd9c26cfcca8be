// SPDX-License-Identifier: MIT
// CombineReports (solvers/solver.h): a solve made of several reports the last one's state,
// every one's counts and times, and the first failure with its own message.
#include <gtest/gtest.h>

#include "solvers/solver.h"

namespace jb {
namespace {

Report Level(SolverStatus status, const std::string& message, int iterations, double energy) {
  Report r;
  r.status = status;
  r.message = message;
  r.iterations = iterations;
  r.gradient_evaluations = 10 * iterations;
  r.wall_seconds = 0.001 * iterations;
  r.setup_seconds = iterations == 3 ? 0.5 : 0;
  r.energy = energy;
  return r;
}

TEST(CombineReports, LastStateAllCountsFirstFailure) {
  const Report all = CombineReports({Level(SolverStatus::kConverged, "a", 3, -1.0),
                                     Level(SolverStatus::kMaxIterations, "cap at level 2", 5, -2.0),
                                     Level(SolverStatus::kFailed, "level 3", 7, -3.0)});
  EXPECT_EQ(all.status, SolverStatus::kMaxIterations);
  EXPECT_EQ(all.message, "cap at level 2");
  EXPECT_EQ(all.iterations, 15);
  EXPECT_EQ(all.gradient_evaluations, 150);
  EXPECT_DOUBLE_EQ(all.wall_seconds, 0.015);
  EXPECT_DOUBLE_EQ(all.setup_seconds, 0.5);
  EXPECT_EQ(all.energy, -3.0);

  const Report ok = CombineReports({Level(SolverStatus::kConverged, "a", 3, -1.0),
                                    Level(SolverStatus::kConverged, "b", 4, -2.0)});
  EXPECT_TRUE(ok.converged());
  EXPECT_EQ(ok.message, "b");
  EXPECT_EQ(ok.iterations, 7);
}

}  // namespace
}  // namespace jb
