// SPDX-License-Identifier: MIT
// The figure and plot scripts of paper/ run as child processes: Python is JB_PYTHON if set, else
// Debian's /usr/bin/python3 (which sees python3-matplotlib); the script and its arguments are an
// argument vector given to posix_spawn, never a shell string, so any path works unquoted. The
// child inherits the environment, with `env` entries added or replaced (JB_BINARY for
// figures.py). It waits for the child.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace jb {

std::string PythonExecutable();  // JB_PYTHON, or /usr/bin/python3

// Exit status of `PYTHON SCRIPT ARGS...`; 127 (with a message on standard error) when Python
// cannot be started, 128 + n when the child died of signal n.
int RunPython(const std::string& script, const std::vector<std::string>& args,
              const std::vector<std::pair<std::string, std::string>>& env = {});

}  // namespace jb
