// SPDX-License-Identifier: MIT
// The elastica case's exact solution (shooting on (7)) against Euler's elliptic closed form:
// the difference vanishes like P/EA + P/GA as the rod becomes inextensible and unshearable.
#include <gtest/gtest.h>

#include "bench/cases/elastica.h"

namespace jb {
namespace {

TEST(Elastica, ShootingMatchesEllipticClosedFormForStiffRods) {
  for (double deg : {30.0, 90.0, 150.0}) {
    const double alpha = deg * M_PI / 180;
    const ElasticaClosedForm c = EulerElastica(alpha, 1.0, 1.0);
    for (double EA : {1e4, 1e7}) {
      const ShootingResult s = ElasticaShooting(ElasticaScene(alpha, 1, EA, EA), alpha);
      ASSERT_TRUE(s.converged) << s.message;
      const Vec3 tip = s.beams[0].tip_position_W;
      const double err = std::hypot(tip.x() - c.tip_x, tip.y() - c.deflection);
      // Axial shortening P/EA per unit length; with EA = GA the shear and axial corrections
      // of the buckled shape are of that order too.
      EXPECT_LT(err, 5 * c.P / EA) << deg << " deg, EA " << EA;
      std::printf("[elastica %g deg EA=%g] P %.9f tip (%.9f, %.9f) closed form (%.9f, %.9f)\n", deg,
                  EA, c.P, tip.x(), tip.y(), c.tip_x, c.deflection);
    }
  }
}

// Euler's load at vanishing rotation is the critical load pi^2 EI / (4 L^2).
TEST(Elastica, LoadTendsToTheCriticalLoad) {
  EXPECT_NEAR(EulerElastica(1e-6, 1.0, 1.0).P, M_PI * M_PI / 4, 1e-9);
}

}  // namespace
}  // namespace jb
