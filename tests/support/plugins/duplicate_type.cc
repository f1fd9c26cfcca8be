// SPDX-License-Identifier: MIT
// libjb_plugin_duplicate.so: a well-built plug-in whose register function registers a joint
// type named `pivot` (a built-in): RegisterJointType throws, and LoadPlugin reports it
// (tests/models/plugin_test.cc).
#include "models/joints/joint_type.h"
#include "models/plugin.h"

namespace {
void Register() { jb::RegisterJointType(*jb::FindJointType("pivot")); }
}  // namespace

JB_PLUGIN("duplicate", Register)
