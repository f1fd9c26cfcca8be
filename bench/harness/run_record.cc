// SPDX-License-Identifier: MIT
#include "bench/harness/run_record.h"

#include <gsl/gsl_version.h>
#include <sys/utsname.h>

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

namespace jb {
namespace {

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '"')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '"')) ++i;
  return s.substr(i);
}

// First line of /proc/cpuinfo or /etc/os-release starting with `key`.
std::string FileValue(const std::string& path, const std::string& key, char sep) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) {
      const auto p = line.find(sep);
      if (p != std::string::npos) return Trim(line.substr(p + 1));
    }
  return "unknown";
}

std::string Command(const std::string& cmd) {
  std::array<char, 256> buf{};
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "";
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  pclose(p);
  return Trim(out);
}

}  // namespace

std::string NowIso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

nlohmann::json BuildEnvironmentRecord() {
  utsname u{};
  uname(&u);
  const std::string git = std::string("git -C '") + JB_SOURCE_DIR + "' ";
  const std::string rev = Command(git + "rev-parse HEAD 2>/dev/null");
  const std::string dirty = Command(git + "status --porcelain --untracked-files=no 2>/dev/null");
  return {
      {"format_version", kRunRecordFormatVersion},
      {"machine",
       {{"cpu", FileValue("/proc/cpuinfo", "model name", ':')},
        {"cores", std::thread::hardware_concurrency()},
        {"os", FileValue("/etc/os-release", "PRETTY_NAME", '=')},
        {"kernel", std::string(u.sysname) + " " + u.release},
        {"hostname", std::string(u.nodename)}}},
      {"compiler", {{"id", JB_COMPILER}, {"flags", JB_CXX_FLAGS}, {"build_type", JB_BUILD_TYPE}}},
      {"libraries",
       {{"ceres", JB_CERES_VERSION},
        {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                      "." + std::to_string(EIGEN_MINOR_VERSION)},
        {"gsl", GSL_VERSION},
        {"yaml-cpp", JB_YAMLCPP_VERSION}}},
      {"git", {{"revision", rev.empty() ? "unknown" : rev}, {"dirty", !dirty.empty()}}}};
}

}  // namespace jb
