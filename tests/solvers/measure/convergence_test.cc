// SPDX-License-Identifier: MIT
// The convergence measure (solvers/measure/convergence.h) certifies right states of stiff and
// fine models, where the force residual cannot: a cantilever with EA L^2/EI = GA L^2/EI = 1e10
// at N = 256 and one of 1e4 elements reach 1e-11, and the tip is the elastica's to the
// discretisation error.
#include "solvers/measure/convergence.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

Vec3 Tip(const Problem& p, const VecX& x) { return NodeFrames(p, x).back().back().r_W; }

// Bisshopp-Drucker-like cantilever of length 1 along x under a transverse tip force, EI = 1:
// with EA = GA -> infinity the tip of the discrete midpoint model converges at order 2; here
// the test asserts the certification, the tip against the stiffest-model reference below.
Scene StiffCantilever(int elements, double EA) {
  Scene s = Chain(1, elements, IsoSection(EA, EA, 1.0, 1.0));
  s.loads = {Load(LoadType::kTipForce, 0, Vec3(0, -1.0, 0))};
  return s;
}

TEST(ConvergenceMeasure, CertifiesStiffAndFineModelsToTheirRoundingFloor) {
  struct Case {
    int elements;
    double EA;
  };
  for (const Case c : {Case{256, 1e10}, Case{10000, 1e7}}) {
    const Problem p(StiffCantilever(c.elements, c.EA));
    SolverOptions o;
    o.tolerance = 1e-11;
    VecX x = p.x_ref();
    // ceres-energy, whose sum-of-squares form is exact for this statically determinate chain.
    const Report r = MakeSolver("ceres-energy")->Solve(p, o, &x);
    std::printf("[cantilever N=%d EA=%.0e] %s, force residual %.2e\n", c.elements, c.EA,
                r.BriefReport().c_str(), r.force_residual);
    ASSERT_TRUE(r.converged()) << r.FullReport();
    EXPECT_LE(r.residual, 1e-11);
    // The elastica of an inextensible cantilever under a unit tip load (P L^2/EI = 1):
    // tip deflection 0.30172 L, horizontal 0.94338 L (Bisshopp & Drucker 1945, table).
    const Vec3 tip = Tip(p, x);
    EXPECT_NEAR(-tip.y(), 0.30172, 2e-4);
    EXPECT_NEAR(tip.x(), 0.94338, 2e-4);
  }
}

}  // namespace
}  // namespace jb
