// SPDX-License-Identifier: MIT
// Registration of the joint types: one line per type.
#include "models/joints/composed_joint.h"

namespace jb {

std::unique_ptr<JointModel> MakeJointModel(const JointSpec& spec, const Quat& q_P_ref,
                                           const Mat3& R_PC) {
  PivotPart pivot{spec.axis_index, spec.law, spec.kappa};
  SlidePart slide;
  slide.c_W = spec.slide_axis.normalized();
  slide.c_mat = q_P_ref.conjugate() * slide.c_W;  // R_P,ref^T c: turns with the parent's end
  slide.convected = spec.convected;
  slide.kappa = spec.kappa_slide;
  slide.bound = spec.bound;
  const Quat q_PC(R_PC);
  switch (spec.type) {
    case JointType::kRigid:
      return std::make_unique<ComposedJoint<false, false>>(spec.type, pivot, slide, q_PC);
    case JointType::kPivot:
      return std::make_unique<ComposedJoint<true, false>>(spec.type, pivot, slide, q_PC);
    case JointType::kPrismatic:
      return std::make_unique<ComposedJoint<false, true>>(spec.type, pivot, slide, q_PC);
    case JointType::kCylindrical:
      return std::make_unique<ComposedJoint<true, true>>(spec.type, pivot, slide, q_PC);
  }
  return nullptr;
}

}  // namespace jb
