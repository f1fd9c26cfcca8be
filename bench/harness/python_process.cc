// SPDX-License-Identifier: MIT
#include "bench/harness/python_process.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

extern char** environ;

namespace jb {

std::string PythonExecutable() {
  const char* p = std::getenv("JB_PYTHON");
  return p && *p ? p : "/usr/bin/python3";
}

int RunPython(const std::string& script, const std::vector<std::string>& args,
              const std::vector<std::pair<std::string, std::string>>& env) {
  const std::string python = PythonExecutable();
  std::vector<std::string> argv_s = {python, script};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment: ours, with the entries of `env` replaced or added.
  std::vector<std::string> env_s;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& [k, v] : env) replaced = replaced || entry.rfind(k + "=", 0) == 0;
    if (!replaced) env_s.push_back(entry);
  }
  for (const auto& [k, v] : env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (err != 0) {
    std::cerr << "jointbench: cannot start " << python << " (JB_PYTHON): " << std::strerror(err)
              << "\n";
    return 127;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 127;
}

}  // namespace jb
