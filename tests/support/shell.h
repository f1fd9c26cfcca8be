// SPDX-License-Identifier: MIT
// A shell command line from a test: its standard output and error, merged, and its exit status.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <utility>

namespace jb::testing {

inline std::pair<std::string, int> Shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {"", -1};
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  return {out, WEXITSTATUS(rc)};
}

}  // namespace jb::testing
