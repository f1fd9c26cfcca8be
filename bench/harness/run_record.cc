// SPDX-License-Identifier: MIT
#include "bench/harness/run_record.h"

#include <gsl/gsl_version.h>
#include <sys/utsname.h>

#include <Eigen/Core>
#include <chrono>
#include <ctime>
#include <fstream>
#include <thread>

#include "bench/harness/build_info.h"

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
      // The revision the binary was built from (cmake/build_info.cmake), not the tree's now.
      {"git", {{"revision", BuildRevision()}, {"dirty", BuildDirty()}}}};
}

}  // namespace jb
