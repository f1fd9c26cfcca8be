// SPDX-License-Identifier: MIT
#include "bench/harness/build_info.h"

#include <sys/utsname.h>

#include "bench/harness/run_record.h"

namespace jb {

std::string BuildVersion() { return JB_VERSION; }

std::string VersionLine() {
  return std::string("jointbench ") + JB_VERSION + " (revision " + BuildRevision() + ", " +
         (BuildDirty() ? "dirty" : "clean") + ", " + JB_BUILD_TYPE + ", " + JB_COMPILER + ")";
}

nlohmann::json Provenance() {
  utsname u{};
  uname(&u);
  const nlohmann::json env = BuildEnvironmentRecord();
  return {{"version", JB_VERSION},
          {"revision", BuildRevision()},
          {"dirty", BuildDirty()},
          {"build_type", JB_BUILD_TYPE},
          {"compiler", JB_COMPILER},
          {"flags", JB_CXX_FLAGS},
          {"machine", std::string(u.nodename) + ", " + env["machine"]["cpu"].get<std::string>()},
          {"date", NowIso8601()}};
}

}  // namespace jb
