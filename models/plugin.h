// SPDX-License-Identifier: MIT
// Plug-ins: joint types and solvers built out of tree into a shared object (PLUGIN.so) and
// loaded at run time (`--plugin PATH.so` on every command, a scene's or suite's
// `plugins: [PATH.so, ...]`, Python's `plugins=[...]`). docs/plugins.md is the guide;
// examples/joint-plugin/ a complete plug-in project.
//
// Contract of a plug-in:
//   * it is built against an installed jointbench with CMake, find_package(jointbench CONFIG)
//     and target_link_libraries(PLUGIN PRIVATE jointbench::jointbench), so that it links the
//     host's libjointbench.so (one registry per process) and is compiled with the options that
//     must match (C++20, -march, hence Eigen's alignment; JB_VERSION and JB_MARCH, which this
//     header needs);
//   * exactly one of its files writes JB_PLUGIN("name", RegisterFunction) at namespace scope,
//     which defines the entry symbol `extern "C" const JbPluginInfo* jointbench_plugin()`;
//   * RegisterFunction() registers its joint types (jb::RegisterJointType,
//     models/joints/joint_type.h) and solvers (jb::RegisterSolver, solvers/solver.h); it may
//     throw a std::exception (a duplicate name, a bad declaration), which the host reports as
//     a load error. It runs once per process, after the checks below passed.
//
// What the host (LoadPlugin) does, in this order; each failure throws PluginError whose what()
// names the file and what is wrong, and the command exits 2:
//   1. the file must exist (a missing file);
//   2. dlopen(RTLD_NOW | RTLD_LOCAL) (not a shared object, unresolved symbols: dlerror's text);
//   3. dlsym("jointbench_plugin") (a missing entry symbol);
//   4. JbPluginInfo::info_version == JB_PLUGIN_INFO_VERSION, then jointbench_version ==
//      the host's JB_VERSION (a plug-in built for another version), then abi == the host's
//      (JB_PLUGIN_ABI below: compiler and major version, C++ standard, -march and the vector
//      instruction sets it enables, Eigen's alignment, the libstdc++ string ABI): the message
//      lists each field that differs, the plug-in's value and the host's;
//   5. register_plugin().
// A path already loaded (the same file, by its canonical path) is a no-op. Plug-ins are never
// unloaded. LoadPlugin is thread-safe; registration is for start-up: do not load plug-ins
// while another thread solves or reads a scene.
#pragma once

#include <Eigen/Core>  // EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_MAX_ALIGN_BYTES
#include <stdexcept>
#include <string>
#include <vector>

#if !defined(JB_VERSION) || !defined(JB_MARCH)
// Both are definitions of the CMake target jointbench::jointbench: build against it.
#error "models/plugin.h needs JB_VERSION and JB_MARCH: link the target jointbench::jointbench"
#endif

#define JB_PLUGIN_STR_(x) #x
#define JB_PLUGIN_STR(x) JB_PLUGIN_STR_(x)

#if defined(__clang__)
#define JB_PLUGIN_ABI_COMPILER "clang " JB_PLUGIN_STR(__clang_major__)
#elif defined(__GNUC__)
#define JB_PLUGIN_ABI_COMPILER "gcc " JB_PLUGIN_STR(__GNUC__)
#else
#define JB_PLUGIN_ABI_COMPILER "unknown"
#endif

// The vector instruction sets that change code generation and Eigen's layout of fixed-size
// types (what -march enables).
#if defined(__AVX512F__)
#define JB_PLUGIN_ABI_AVX512 "+avx512f"
#else
#define JB_PLUGIN_ABI_AVX512 ""
#endif
#if defined(__AVX2__)
#define JB_PLUGIN_ABI_AVX2 "+avx2"
#else
#define JB_PLUGIN_ABI_AVX2 ""
#endif
#if defined(__AVX__)
#define JB_PLUGIN_ABI_AVX "+avx"
#else
#define JB_PLUGIN_ABI_AVX ""
#endif
#if defined(__FMA__)
#define JB_PLUGIN_ABI_FMA "+fma"
#else
#define JB_PLUGIN_ABI_FMA ""
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define JB_PLUGIN_ABI_GLIBCXX JB_PLUGIN_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define JB_PLUGIN_ABI_GLIBCXX "none"
#endif

// The ABI string, `key=value;...`, of the translation unit that expands it: the host's is
// expanded in models/plugin.cc, a plug-in's in its JB_PLUGIN line.
#define JB_PLUGIN_ABI_CXX ";c++=" JB_PLUGIN_STR(__cplusplus)
#define JB_PLUGIN_ABI_ISA \
  ";isa=sse2" JB_PLUGIN_ABI_AVX JB_PLUGIN_ABI_AVX2 JB_PLUGIN_ABI_FMA JB_PLUGIN_ABI_AVX512
#define JB_PLUGIN_ABI_EIGEN                                                      \
  ";eigen_align=" JB_PLUGIN_STR(EIGEN_MAX_STATIC_ALIGN_BYTES) "/" JB_PLUGIN_STR( \
      EIGEN_MAX_ALIGN_BYTES)
// The revision of the layouts of the shared structs and classes (Report, JointFrames, the
// StiffnessFactor and BandedLdlt a plug-in solver may hold, ...): raised when a member is added
// or changed, since a plug-in built with the old layout would read or write
// past the end of the new one (Report is returned by value across the boundary).
#define JB_PLUGIN_ABI_LAYOUT ";layout=3"
#define JB_PLUGIN_ABI                                      \
  "compiler=" JB_PLUGIN_ABI_COMPILER JB_PLUGIN_ABI_CXX     \
  ";march=" JB_MARCH JB_PLUGIN_ABI_ISA JB_PLUGIN_ABI_EIGEN \
  ";glibcxx_cxx11_abi=" JB_PLUGIN_ABI_GLIBCXX JB_PLUGIN_ABI_LAYOUT

// The layout of JbPluginInfo; a plug-in with another one is refused before any other field is
// read.
#define JB_PLUGIN_INFO_VERSION 1

extern "C" {
// What the entry symbol returns (a pointer to static storage of the plug-in).
struct JbPluginInfo {
  int info_version;                // JB_PLUGIN_INFO_VERSION
  const char* jointbench_version;  // JB_VERSION the plug-in was built against
  const char* abi;                 // JB_PLUGIN_ABI of the plug-in's build
  const char* name;                // the plug-in's name, for messages and LoadedPlugins
  void (*register_plugin)();       // registers its joint types and solvers; may throw
};
}

// Defines the entry symbol. NAME: a string literal; REGISTER: a function `void()`.
#define JB_PLUGIN(NAME, REGISTER)                                                              \
  extern "C" __attribute__((visibility("default"))) const JbPluginInfo* jointbench_plugin() {  \
    static const JbPluginInfo info = {JB_PLUGIN_INFO_VERSION, JB_VERSION, JB_PLUGIN_ABI, NAME, \
                                      REGISTER};                                               \
    return &info;                                                                              \
  }

namespace jb {

inline constexpr char kPluginEntrySymbol[] = "jointbench_plugin";

// A plug-in that cannot be loaded: what() is "plug-in PATH: what is wrong".
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads, checks and registers the plug-in at `path` (relative: to the working directory), as
// above. Throws PluginError.
void LoadPlugin(const std::string& path);

struct LoadedPlugin {
  std::string path;  // canonical
  std::string name;  // JbPluginInfo::name
};
// The plug-ins loaded so far, in load order.
std::vector<LoadedPlugin> LoadedPlugins();

// The host's version and ABI string (JB_VERSION, JB_PLUGIN_ABI of the library's build).
std::string HostVersion();
std::string HostPluginAbi();

// The fields of two ABI strings that differ, "march: the plug-in's -march=x86-64, this
// jointbench's -march=x86-64-v3; ..."; empty when they are equal.
std::string AbiDifference(const std::string& plugin_abi, const std::string& host_abi);

}  // namespace jb
