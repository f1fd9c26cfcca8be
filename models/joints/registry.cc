// SPDX-License-Identifier: MIT
// The registered joint types: one line per type below, in the order `jointbench joints` lists
// them and the scene reader's messages name them. Each XJointType() is defined in its joint's own
// file (models/joints/*.cc) and returns the type's one description (models/joints/joint_type.h).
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

const std::vector<JointType>& JointTypes() {
#define JB_JOINT_TYPE_ENTRY(F) F(),
  static const std::vector<JointType> types = {JB_JOINT_TYPES(JB_JOINT_TYPE_ENTRY)};
#undef JB_JOINT_TYPE_ENTRY
  return types;
}

}  // namespace jb
