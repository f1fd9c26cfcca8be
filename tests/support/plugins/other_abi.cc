// SPDX-License-Identifier: MIT
// libjb_plugin_other_abi.so: a plug-in of this version compiled with another -march (hence
// other vector instruction sets and Eigen alignment; CMakeLists.txt sets its flags), which
// LoadPlugin must refuse before registering anything: its register function aborts the process
// (tests/models/plugin_test.cc).
#include <cstdlib>

#include "models/plugin.h"

namespace {
void Register() { std::abort(); }
}  // namespace

JB_PLUGIN("other-abi", Register)
