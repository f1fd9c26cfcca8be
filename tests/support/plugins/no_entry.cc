// SPDX-License-Identifier: MIT
// libjb_plugin_no_entry.so: a shared object without the entry symbol jointbench_plugin, which
// LoadPlugin must refuse (tests/models/plugin_test.cc).
extern "C" int not_a_jointbench_plugin() { return 42; }
