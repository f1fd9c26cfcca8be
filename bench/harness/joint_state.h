// SPDX-License-Identifier: MIT
// The coordinates of joint k at a state x, as every output reports them (the solution JSON,
// VTK, figures): its type name, angle (rad, 0 without one), slide (L, 0 without one) and
// whether the slide rests on its stop (solvers/measure/force_residual.h AtBound).
#pragma once

#include <string>

#include "models/problem.h"

namespace jb {

struct JointState {
  std::string type;  // rigid | pivot | prismatic | cylindrical
  double angle = 0, slide = 0;
  bool at_bound = false;
};

JointState JointStateAt(const Problem& problem, const VecX& x, int k);
const char* JointTypeName(JointType t);

}  // namespace jb
