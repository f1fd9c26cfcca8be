// SPDX-License-Identifier: MIT
// A joint type that only the test binary registers (tests/support/screw_joint.cc): a screw
// joint `{type: test-screw, axis: i, kappa: K, pitch: p}` written against the public joint
// interface, so that the every-joint-type tests cover a type registered outside models/.
#pragma once

namespace jb::testing {

inline constexpr const char* kScrewJointType = "test-screw";

// Registers the type once per process (later calls are no-ops). Not at static initialisation:
// tests that list the built-ins (`jointbench joints` against JointTypes()) must not see it.
void RegisterScrewJoint();

}  // namespace jb::testing
