// SPDX-License-Identifier: MIT
#include "bench/harness/data_files.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace jb {
namespace {

// The installed data folder relative to the library's folder (CMakeLists.txt: from
// CMAKE_INSTALL_LIBDIR to CMAKE_INSTALL_DATADIR/jointbench, "../share/jointbench").
#ifndef JB_LIB_TO_DATA
#define JB_LIB_TO_DATA "../share/jointbench"
#endif

std::string InstalledDataDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&InstalledDataDir), &info) == 0 || !info.dli_fname) return "";
  std::error_code ec;
  const std::filesystem::path lib = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) return "";
  const std::filesystem::path dir = (lib.parent_path() / JB_LIB_TO_DATA).lexically_normal();
  return std::filesystem::is_regular_file(dir / "paper" / "figures.py", ec) ? dir.string() : "";
}

}  // namespace

std::string DataDir() {
  if (const char* env = std::getenv("JB_DATA_DIR"); env && *env) return env;
  static const std::string installed = InstalledDataDir();
  if (!installed.empty()) return installed;
  return JB_SOURCE_DIR;
}

std::string DataFile(const std::string& relative) { return DataDir() + "/" + relative; }

}  // namespace jb
