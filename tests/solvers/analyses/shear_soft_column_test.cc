// SPDX-License-Identifier: MIT
// Shear-soft columns past their critical load, as a new user tries them: clamped-free, L = 1,
// EI = GJ = 1, EA = 50, GA L^2/EI from 1 to 1e3, a tip force -1 along the axis, perfect (no
// imperfection). The exact critical load factor of this model (Reissner's shear and extension)
// solves P (1 + P (1/GA - 1/EA)) = pi^2 EI / (4 L^2).
//   * `critical` finds it at N = 16, 32 and 64 for every GA, converging at order 2 (the
//     refinement stops at the bracket when the tangent at the secant point is singular to
//     rounding, solvers/analyses/buckling.cc);
//   * from the reference state, at 1.05, 2 and 3 times the critical load, with both kinematics,
//     every solver with its default options ends converged at a stable state (escape_saddles
//     moves the flows and ceres-energy off the straight saddle, solvers/saddle_escape.h; the
//     family of turned buckled states is a zero mode, not an instability,
//     solvers/linalg/zero_modes.h), buckled (its energy below the straight state's
//     -P^2 L / (2 EA)), and every solver's energy is the same to 1e-7.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/scene/scene_reader.h"
#include "solvers/analyses/buckling.h"
#include "solvers/solver.h"

namespace jb {
namespace {

Scene Column(double GA, const std::string& kinematics = "midpoint") {
  return ReadSceneString("name: shear-soft\nkinematics: " + kinematics +
                             "\nbeams:\n  - {id: c, length: 1, elements: 16, section: {EA: 50, "
                             "GA: " +
                             std::to_string(GA) +
                             ", EI: 1, GJ: 1}, direction: [1, 0, 0]}\n"
                             "support: {type: clamp}\n"
                             "loads:\n  - {type: tip_force, beam: c, value: [-1, 0, 0]}\n",
                         "shear-soft.yaml");
}

double ExactCritical(double GA) {
  const double a = 1 / GA - 1.0 / 50, c = M_PI * M_PI / 4;
  return (-1 + std::sqrt(1 + 4 * a * c)) / (2 * a);
}

TEST(ShearSoftColumn, CriticalLoadAtEveryMeshAtOrderTwo) {
  for (double GA : {1.0, 3.0, 8.0, 30.0, 1000.0}) {
    const double exact = ExactCritical(GA);
    double error[3];
    for (int i = 0; i < 3; ++i) {
      BucklingOptions bo;
      bo.elements_override = 16 << i;
      const BucklingResult r = FindCriticalLoad(Column(GA), *MakeSolver("newton-rtr"), {}, bo);
      ASSERT_TRUE(r.found) << "GA " << GA << ", N " << bo.elements_override << ": " << r.message;
      error[i] = std::abs(r.lambda_cr - exact) / exact;
      std::printf("GA %g N %d: lambda_cr %.9f (exact %.9f), relative error %.3e\n", GA,
                  bo.elements_override, r.lambda_cr, exact, error[i]);
    }
    EXPECT_NEAR(std::log2(error[1] / error[2]), 2.0, 0.15) << "GA " << GA;
    EXPECT_LT(error[2], 5e-4) << "GA " << GA;
  }
}

TEST(ShearSoftColumn, EverySolverEndsAtTheStableBuckledState) {
  for (double GA : {1.0, 8.0, 1000.0})
    for (double times : {1.05, 2.0, 3.0})
      for (const char* kinematics : {"midpoint", "helicoidal"}) {
        const double lambda = times * ExactCritical(GA);
        const Problem p(Column(GA, kinematics), {0, lambda});
        const double straight = -lambda * lambda / (2 * 50.0);
        double first = std::nan("");
        for (const std::string& solver : SolverNames()) {
          VecX x = p.x_ref();
          const Report r = MakeSolver(solver)->Solve(p, SolverOptions{}, &x);
          const std::string where = solver + ", GA " + std::to_string(GA) + ", " +
                                    std::to_string(times) + " P_cr, " + kinematics;
          ASSERT_TRUE(r.converged()) << where << "\n" << r.FullReport();
          EXPECT_EQ(r.negative_eigenvalues, 0) << where << ": " << r.message;
          EXPECT_LT(r.energy, straight - 1e-3 * std::abs(straight)) << where;
          if (std::isnan(first)) first = r.energy;
          EXPECT_NEAR(r.energy, first, 1e-7 * std::abs(first)) << where;
        }
      }
}

// The option is honoured: off, a flow from the exact reference state stays on the straight
// saddle and says so.
TEST(ShearSoftColumn, WithoutEscapeAFlowStaysOnTheSaddleAndSaysSo) {
  const Problem p(Column(8), {0, 2 * ExactCritical(8)});
  SolverOptions o;
  o.escape_saddles = false;
  VecX x = p.x_ref();
  const Report r = MakeSolver("gradient-flow-h1")->Solve(p, o, &x);
  ASSERT_TRUE(r.converged()) << r.FullReport();
  EXPECT_EQ(r.negative_eigenvalues, 2);  // the two bending planes of the isotropic section
  EXPECT_NE(r.message.find("the equilibrium is unstable (2 negative eigenvalues); "
                           "escape_saddles is off"),
            std::string::npos)
      << r.message;
  EXPECT_NEAR(r.energy, -std::pow(2 * ExactCritical(8), 2) / 100, 1e-9);
}

}  // namespace
}  // namespace jb
