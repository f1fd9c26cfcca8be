// SPDX-License-Identifier: MIT
// The registered joint types: one line per type below, in the order `jointbench joints` lists
// them and the scene reader's messages name them. Each XJointType() is defined in its joint's own
// file (models/joints/*.cc) and returns the type's one description (models/joints/joint_type.h).
// Plug-ins add theirs after these with RegisterJointType (models/plugin.h).
#include <algorithm>
#include <stdexcept>

#include "models/joints/joint_type.h"

#define JB_JOINT_TYPES(X) \
  X(RigidJointType)       \
  X(PivotJointType)       \
  X(PrismaticJointType)   \
  X(CylindricalJointType) \
  X(UniversalJointType)   \
  X(SphericalJointType)   \
  // one line per type, above

namespace jb {

#define JB_DECLARE_JOINT_TYPE(F) JointType F();
JB_JOINT_TYPES(JB_DECLARE_JOINT_TYPE)
#undef JB_DECLARE_JOINT_TYPE

namespace {

std::deque<JointType>& Registry() {
#define JB_JOINT_TYPE_ENTRY(F) F(),
  // Never destroyed: a plug-in's types hold its code, which is never unloaded.
  static std::deque<JointType>* types =
      new std::deque<JointType>{JB_JOINT_TYPES(JB_JOINT_TYPE_ENTRY)};
#undef JB_JOINT_TYPE_ENTRY
  return *types;
}

}  // namespace

const std::deque<JointType>& JointTypes() { return Registry(); }

size_t BuiltInJointTypeCount() {
#define JB_COUNT_JOINT_TYPE(F) +1
  return 0 JB_JOINT_TYPES(JB_COUNT_JOINT_TYPE);
#undef JB_COUNT_JOINT_TYPE
}

void RegisterJointType(JointType type) {
  const std::string what = "RegisterJointType(\"" + type.name + "\"): ";
  if (type.name.empty()) throw std::invalid_argument(what + "the type has no name");
  if (FindJointType(type.name)) throw std::invalid_argument(what + "the type is registered");
  if (!type.make) throw std::invalid_argument(what + "the type has no `make` (its model)");
  static const char* const kDrawKinds[] = {"rigid",        "pivot", "sleeve",
                                           "pivot+sleeve", "cross", "ball"};
  if (std::find(std::begin(kDrawKinds), std::end(kDrawKinds), type.draw_kind) ==
      std::end(kDrawKinds))
    throw std::invalid_argument(what + "draw_kind '" + type.draw_kind +
                                "' is not one of rigid, pivot, sleeve, pivot+sleeve, cross, ball");
  for (size_t i = 0; i < type.keys.size(); ++i) {
    const std::string& key = type.keys[i].name;
    if (key.empty() || key == "type")
      throw std::invalid_argument(what + "a key is named '" + key + "'");
    for (size_t j = 0; j < i; ++j)
      if (type.keys[j].name == key)
        throw std::invalid_argument(what + "key '" + key + "' is declared twice");
  }
  Registry().push_back(std::move(type));
}

}  // namespace jb
