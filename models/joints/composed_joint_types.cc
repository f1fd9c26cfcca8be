// SPDX-License-Identifier: MIT
// The four joints of the report as registered types (models/joints/joint_type.h): rigid, pivot
// (13)-(15), prismatic (30)-(34), cylindrical (35)-(37), each a ComposedJoint of a pivot part
// and a slide part (models/joints/composed_joint.h). Their scene keys are a contract
// (docs/scenes.md): names, kinds, defaults and messages are those of the scene files in use.
#include <limits>
#include <memory>

#include "models/joints/composed_joint.h"
#include "models/joints/joint_type.h"

namespace jb {
namespace {

JointKey SharedDirector() {
  return DirectorKey("axis",
                     "the shared director i_1 = i_2 of (13); the child's `rotation` must keep it");
}
JointKey PivotStiffness() {
  return NumberKey("kappa", "a pivot spring stiffness > 0", "kappa_1 of (14), F L / rad").Above(0);
}
JointKey PivotLawKey() {
  return ChoiceKey("law", {"cosine", "linear"},
                   "Q = kappa (1 - cos phi) (the report's (25), sign fixed) or kappa phi^2 / 2");
}
JointKey SlideAxis(const char* name) {
  return UnitVectorKey(name, "the slide axis c_1 of (30), a 3-vector",
                       "the slide axis c_1 of (30), world components in the reference state");
}
JointKey SlideStiffness(const char* name, const char* doc) {
  return NumberKey(name, "a slide spring stiffness > 0", doc).Above(0);
}
JointKey Bound() {
  return NumberKey("bound", "a bound B > 0 of the stop |slide| <= B (omit it for no stop)",
                   "the stop B of (33), -B <= slide <= B, L")
      .Above(0)
      .Default(std::numeric_limits<double>::infinity(), "none (no stop)");
}
JointKey Convected() {
  return BoolKey("convected",
                 "false: c_1 fixed in space (the report); true: c_1 turns with the parent's end");
}

PivotPart PivotOf(const JointSpec& s) {
  return PivotPart{s.Director("axis"), s.Law("law"), s.Number("kappa")};
}

SlidePart SlideOf(const JointSpec& s, const JointFrames& f, const char* axis, const char* kappa) {
  SlidePart slide;
  slide.c_W = s.Vector(axis);
  slide.c_mat = f.q_P_ref.conjugate() * slide.c_W;  // R_P,ref^T c: turns with the parent's end
  slide.convected = s.Flag("convected");
  slide.kappa = s.Number(kappa);
  slide.bound = s.Number("bound");
  return slide;
}

std::optional<JointCheckError> KeepsAxis(const JointSpec& s, const JointChain& c) {
  return CheckKeptDirector(s, "axis", c);
}

}  // namespace

JointType RigidJointType() {
  return {"rigid",
          "the child continues the parent's end rigidly: R_C = R_P R_PC, r_C = r_P",
          {},
          "rigid",
          nullptr,
          [](const JointSpec&, const JointFrames& f) -> std::unique_ptr<JointModel> {
            return std::make_unique<ComposedJoint<false, false>>(PivotPart{}, SlidePart{},
                                                                 Quat(f.R_PC));
          }};
}

JointType PivotJointType() {
  return {"pivot",
          "(13)-(15): a turn phi about a shared director, R_C = R_P Rot(e_a, phi) R_PC",
          {SharedDirector(), PivotStiffness(), PivotLawKey()},
          "pivot",
          KeepsAxis,
          [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
            return std::make_unique<ComposedJoint<true, false>>(PivotOf(s), SlidePart{},
                                                                Quat(f.R_PC));
          }};
}

JointType PrismaticJointType() {
  return {"prismatic",
          "(30)-(34): a slide delta along c_1, r_C = r_P + delta c, frames rigid",
          {SlideAxis("axis"), SlideStiffness("kappa", "hat kappa_1 of (31), F / L"), Bound(),
           Convected()},
          "sleeve",
          nullptr,
          [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
            return std::make_unique<ComposedJoint<false, true>>(
                PivotPart{}, SlideOf(s, f, "axis", "kappa"), Quat(f.R_PC));
          }};
}

JointType CylindricalJointType() {
  return {"cylindrical",
          "(35)-(37): a pivot and a prismatic joint together, angle then slide",
          {SharedDirector(), PivotStiffness(), PivotLawKey(), SlideAxis("slide_axis"),
           SlideStiffness("kappa_slide", "hat kappa_1 of (37), F / L"), Bound(), Convected()},
          "pivot+sleeve",
          KeepsAxis,
          [](const JointSpec& s, const JointFrames& f) -> std::unique_ptr<JointModel> {
            return std::make_unique<ComposedJoint<true, true>>(
                PivotOf(s), SlideOf(s, f, "slide_axis", "kappa_slide"), Quat(f.R_PC));
          }};
}

}  // namespace jb
