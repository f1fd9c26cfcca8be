// SPDX-License-Identifier: MIT
// The state of joint k at x, as every output reports it (the solution JSON, VTK, figures), read
// from its registered type and its model alone (models/joints/joint_type.h): the type's name,
// the model's coordinates by name, whether a bounded coordinate rests on its stop
// (solvers/stops/slide_stops.h AtBound), and the drawing hints.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "models/problem.h"

namespace jb {

struct JointState {
  std::string type;  // the scene's joint type
  // The joint's own state: its coordinates by name (pivot: angle; prismatic: slide; cylindrical:
  // angle, slide; universal: angle1, angle2; spherical: rotation_1..3), JointModel::State.
  std::vector<std::pair<std::string, double>> values;
  // The output contract's values: those named `angle` and `slide`, 0 without one.
  double angle = 0, slide = 0;
  bool at_bound = false;  // a bounded coordinate on its stop
  // Drawing hints: the type's kind ("rigid", "pivot", "sleeve", "pivot+sleeve", "cross", ...)
  // and the model's axes in world components at x.
  std::string draw_kind;
  std::vector<Vec3> draw_axes;
};

JointState JointStateAt(const Problem& problem, const VecX& x, int k);

}  // namespace jb
