// SPDX-License-Identifier: MIT
// A child process run with tests/support/write_stall.cc preloaded (JB_WRITE_STALL, set by CMake
// to the library's path): it stops in the middle of its first write under `stall_path` (after
// `lines` newlines written there), where the test kills or signals it.
//
//   StalledProcess p({JB_BINARY, "merge", ...}, dir + "/", 0, marker);
//   ASSERT_TRUE(p.WaitForStall()) << p.Describe();   // it is inside the write now
//   p.KillGroup(SIGKILL); p.Reap();                 // or p.SignalStalledThread(SIGTERM)
//
// The child is the leader of its own process group, so that KillGroup reaches what it started
// (figures runs python3 under /bin/sh). The waits end on events: the marker file appearing or the
// child exiting; the only bound is one a healthy child never nears (a hung child, which ctest's
// TIMEOUT would otherwise end).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

namespace jb::testing {

class StalledProcess {
 public:
  StalledProcess(const std::vector<std::string>& argv, const std::string& stall_path, long lines,
                 const std::string& marker)
      : marker_(marker) {
    std::filesystem::remove(marker_);
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string v = *e;
      if (v.rfind("LD_PRELOAD=", 0) != 0 && v.rfind("JB_STALL_", 0) != 0) env.push_back(v);
    }
    env.push_back(std::string("LD_PRELOAD=") + JB_WRITE_STALL);
    env.push_back("JB_STALL_PATH=" + stall_path);
    env.push_back("JB_STALL_LINES=" + std::to_string(lines));
    env.push_back("JB_STALL_MARKER=" + marker_);
    std::vector<char*> args, envp;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      const int null = open("/dev/null", O_RDWR);
      dup2(null, 0);
      dup2(null, 1);
      dup2(null, 2);
      execve(args[0], args.data(), envp.data());
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);  // also here: no race with the first KillGroup
  }
  ~StalledProcess() {
    if (pid_ > 0 && !reaped_) {
      KillGroup(SIGKILL);
      Reap();
    }
  }
  StalledProcess(const StalledProcess&) = delete;
  StalledProcess& operator=(const StalledProcess&) = delete;

  // True once the marker exists (a write under stall_path is stalled); false when the child
  // exited first (it wrote nothing there, or the library is not in effect).
  bool WaitForStall() {
    for (long i = 0; i < 25000; ++i) {  // 10 ms each: 250 s, a bound only a hung child meets
      if (std::filesystem::exists(marker_)) return true;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = status;
        return false;
      }
      usleep(10000);
    }
    return false;
  }
  // The child's group (only while the child is not reaped: its group id cannot be reused then).
  void KillGroup(int sig) const {
    if (!reaped_) kill(-pid_, sig);
  }
  // `sig` to the stalled thread (its id is in the marker), whose pause() then returns and whose
  // write completes after the handler ran there.
  bool SignalStalledThread(int sig) const {
    long pid = 0, tid = 0;
    std::ifstream(marker_) >> pid >> tid;
    return tid > 0 && syscall(SYS_tgkill, pid, tid, sig) == 0;
  }
  // Waits for the child; its wait status.
  int Reap() {
    if (!reaped_) {
      waitpid(pid_, &status_, 0);
      reaped_ = true;
    }
    return status_;
  }
  std::string Describe() const {
    if (!reaped_) return "child " + std::to_string(pid_) + " running";
    if (WIFEXITED(status_)) return "child exited " + std::to_string(WEXITSTATUS(status_));
    return "child killed by signal " + std::to_string(WTERMSIG(status_));
  }

 private:
  std::string marker_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

}  // namespace jb::testing
