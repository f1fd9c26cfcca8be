// SPDX-License-Identifier: MIT
#include "bench/harness/joint_state.h"

#include "solvers/measure/force_residual.h"
#include "solvers/stops/slide_stops.h"

namespace jb {

const char* JointTypeName(JointType t) {
  switch (t) {
    case JointType::kRigid: return "rigid";
    case JointType::kPivot: return "pivot";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kCylindrical: return "cylindrical";
  }
  return "?";
}

JointState JointStateAt(const Problem& problem, const VecX& x, int k) {
  const JointModel& j = problem.joint(k);
  const auto& cb = problem.joint_layout(k).coord_blocks;
  JointState s;
  s.type = JointTypeName(j.Type());
  for (int i = 0; i < j.NumCoordinates(); ++i) {
    const Block& b = problem.blocks()[cb[i]];
    if (j.Kind(i) == CoordinateKind::kAngle) {
      s.angle = x[b.offset];
    } else {
      s.slide = x[b.offset];
      s.at_bound = AtBound(b, s.slide);
    }
  }
  return s;
}

}  // namespace jb
