// SPDX-License-Identifier: MIT
// Euler's elastica (bench/cases/elastica_case.cc), exposed for its tests.
#pragma once

#include "bench/cases/reference/shooting.h"
#include "models/scene/scene.h"

namespace jb {

struct ElasticaClosedForm {
  double P;           // load for the tip rotation alpha, F
  double tip_x;       // tip position along the column, L
  double deflection;  // tip deflection, L
};
// Inextensible, unshearable rod of stiffness EI and length L, tip rotation alpha (rad).
ElasticaClosedForm EulerElastica(double alpha, double EI, double L);
// The clamped column of the case (L = 1, EI = 1 in the plane x-y) under the load of alpha.
Scene ElasticaScene(double alpha, int elements, double EA, double GA);
// Its shooting solution on the buckled branch of positive deflection.
ShootingResult ElasticaShooting(const Scene& scene, double alpha);

}  // namespace jb
