// SPDX-License-Identifier: MIT
// libjb_plugin_other_version.so: a plug-in that says it was built for another jointbench
// version (with the host's ABI string), which LoadPlugin must refuse before registering
// anything: its register function aborts the process (tests/models/plugin_test.cc).
#include <cstdlib>

#include "models/plugin.h"

namespace {
void Register() { std::abort(); }
}  // namespace

extern "C" __attribute__((visibility("default"))) const JbPluginInfo* jointbench_plugin() {
  static const JbPluginInfo info = {JB_PLUGIN_INFO_VERSION, "0.0.1-other", JB_PLUGIN_ABI,
                                    "other-version", Register};
  return &info;
}
