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
  std::vector<double> coords;
  for (int i = 0; i < j.NumCoordinates(); ++i) {
    const Block& b = problem.blocks()[layout.coord_blocks[i]];
    const double v = x[b.offset];
    const std::string name = j.CoordinateName(i);
    coords.push_back(v);
    s.values.emplace_back(name, v);
    if (name == "angle") s.angle = v;
    if (name == "slide") s.slide = v;
    s.at_bound = s.at_bound || AtBound(b, v);
  }
  if (const JointType* t = FindJointType(s.type)) s.draw_kind = t->draw_kind;
  const BeamLayout& parent = problem.beams()[layout.parent];
  const Block& qb = problem.blocks()[parent.QuaternionBlock(parent.elements)];
  const Quat qn =
      Quat(x[qb.offset], x[qb.offset + 1], x[qb.offset + 2], x[qb.offset + 3]).normalized();
  const double q_P[4] = {qn.w(), qn.x(), qn.y(), qn.z()};
  s.draw_axes = j.DrawAxes(q_P, coords.data());
  return s;
}

}  // namespace jb
