// SPDX-License-Identifier: MIT
#include "bench/harness/joint_state.h"

#include "models/joints/joint_type.h"
#include "solvers/stops/slide_stops.h"

namespace jb {

JointState JointStateAt(const Problem& problem, const VecX& x, int k) {
  const JointModel& j = problem.joint(k);
  const JointLayout& layout = problem.joint_layout(k);
  JointState s;
  s.type = problem.scene().joints[k].type;
  double coords[kMaxJointAmbient];
  JointCoordinates(problem, k, x, coords);
  for (const NamedValue& v : j.State(coords)) {
    s.values.emplace_back(v.name, v.value);
    if (v.name == "angle") s.angle = v.value;
    if (v.name == "slide") s.slide = v.value;
  }
  for (int blk : layout.coord_blocks) {
    const Block& b = problem.blocks()[blk];
    s.at_bound = s.at_bound || AtBound(b, x[b.offset]);
  }
  if (const JointType* t = FindJointType(s.type)) s.draw_kind = t->draw_kind;
  const BeamLayout& parent = problem.beams()[layout.parent];
  const Block& qb = problem.blocks()[parent.QuaternionBlock(parent.elements)];
  const Quat qn =
      Quat(x[qb.offset], x[qb.offset + 1], x[qb.offset + 2], x[qb.offset + 3]).normalized();
  const double q_P[4] = {qn.w(), qn.x(), qn.y(), qn.z()};
  s.draw_axes = j.DrawAxes(q_P, coords);
  return s;
}

}  // namespace jb
