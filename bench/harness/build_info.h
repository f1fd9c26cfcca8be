// SPDX-License-Identifier: MIT
// Where this binary comes from, fixed when it is built: the project version (CMake's
// project(VERSION)), the git revision of the source tree and whether its tracked files differed
// from that revision (both written into the build tree by cmake/build_info.cmake at every
// build, "unknown" outside a git checkout), the build type, compiler and flags. Provenance()
// adds the machine and the date of the run: the "provenance" object of every JSON output
// (solve, critical, path's metadata, run.json, race; docs/design.md), `jointbench --version`
// and the Python module's __version__ read the same values.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace jb {

const char* BuildRevision();  // 40 hex digits, or "unknown"
bool BuildDirty();

std::string BuildVersion();  // project(VERSION), e.g. "0.1.0"
// "jointbench 0.1.0 (revision 0123abcd..., clean|dirty, Release, GNU 12.2.0)".
std::string VersionLine();
// {"version", "revision", "dirty", "build_type", "compiler", "flags", "machine", "date"}:
// machine = the host name and CPU model, date = now (UTC, ISO 8601).
nlohmann::json Provenance();

}  // namespace jb
