// SPDX-License-Identifier: MIT
#include "models/plugin.h"

#include <dlfcn.h>

#include <exception>
#include <filesystem>
#include <mutex>
#include <utility>

namespace jb {
namespace {

struct Loaded {
  std::mutex mutex;
  std::vector<LoadedPlugin> plugins;
  std::vector<void*> handles;
};

Loaded& TheLoaded() {
  static Loaded* l = new Loaded;  // never destroyed: plug-ins are never unloaded
  return *l;
}

std::vector<std::pair<std::string, std::string>> AbiFields(const std::string& abi) {
  std::vector<std::pair<std::string, std::string>> fields;
  size_t start = 0;
  while (start <= abi.size()) {
    size_t end = abi.find(';', start);
    if (end == std::string::npos) end = abi.size();
    const std::string item = abi.substr(start, end - start);
    const size_t eq = item.find('=');
    if (!item.empty())
      fields.emplace_back(item.substr(0, eq), eq == std::string::npos ? "" : item.substr(eq + 1));
    start = end + 1;
  }
  return fields;
}

const std::string* Field(const std::vector<std::pair<std::string, std::string>>& fields,
                         const std::string& key) {
  for (const auto& [k, v] : fields)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace

std::string HostVersion() { return JB_VERSION; }
std::string HostPluginAbi() { return JB_PLUGIN_ABI; }

std::string AbiDifference(const std::string& plugin_abi, const std::string& host_abi) {
  const auto theirs = AbiFields(plugin_abi);
  const auto ours = AbiFields(host_abi);
  std::string out;
  auto add = [&](const std::string& key, const std::string* p, const std::string* h) {
    out += (out.empty() ? "" : "; ") + key + ": the plug-in's " + (p ? "'" + *p + "'" : "none") +
           ", this jointbench's " + (h ? "'" + *h + "'" : "none");
  };
  for (const auto& [key, value] : ours) {
    const std::string* p = Field(theirs, key);
    if (!p || *p != value) add(key, p, &value);
  }
  for (const auto& [key, value] : theirs)
    if (!Field(ours, key)) add(key, &value, nullptr);
  return out;
}

void LoadPlugin(const std::string& path) {
  const std::string where = "plug-in " + path + ": ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw PluginError(where +
                      "no such file (expected a shared object PLUGIN.so built against "
                      "jointbench, docs/plugins.md)");
  const std::string canonical = std::filesystem::canonical(path, ec).string();
  Loaded& l = TheLoaded();
  const std::lock_guard<std::mutex> lock(l.mutex);
  for (const LoadedPlugin& p : l.plugins)
    if (p.path == canonical) return;
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    throw PluginError(where + "cannot be loaded: " + (e ? e : "dlopen failed"));
  }
  for (void* h : l.handles)
    if (h == handle) return;  // the same object under another path: loaded already
  auto refuse = [&](const std::string& what) {
    dlclose(handle);
    throw PluginError(where + what);
  };
  dlerror();
  void* symbol = dlsym(handle, kPluginEntrySymbol);
  if (!symbol)
    refuse(std::string("has no entry symbol ") + kPluginEntrySymbol +
           " (a jointbench plug-in defines it with JB_PLUGIN(name, register) of "
           "models/plugin.h)");
  using Entry = const JbPluginInfo* (*)();
  const JbPluginInfo* info = reinterpret_cast<Entry>(symbol)();
  if (!info) refuse(std::string(kPluginEntrySymbol) + "() returned no information");
  if (info->info_version != JB_PLUGIN_INFO_VERSION)
    refuse("its plug-in information has layout version " + std::to_string(info->info_version) +
           ", this jointbench reads version " + std::to_string(JB_PLUGIN_INFO_VERSION) +
           " (rebuild the plug-in against this jointbench)");
  const std::string version = info->jointbench_version ? info->jointbench_version : "";
  if (version != HostVersion())
    refuse("built for jointbench " + version + ", this is jointbench " + HostVersion() +
           " (rebuild the plug-in against this jointbench's install)");
  const std::string abi = info->abi ? info->abi : "";
  const std::string difference = AbiDifference(abi, HostPluginAbi());
  if (!difference.empty())
    refuse("built with other ABI-relevant options: " + difference +
           " (build it with jointbench::jointbench's compile options and the same compiler)");
  if (!info->register_plugin) refuse("its plug-in information has no register function");
  const std::string name = info->name ? info->name : "";
  // Registered once, whatever happens: a second load of the path is a no-op.
  l.plugins.push_back({canonical, name});
  l.handles.push_back(handle);
  try {
    info->register_plugin();
  } catch (const std::exception& e) {
    throw PluginError(where + "registering '" + name + "' failed: " + e.what());
  } catch (...) {
    throw PluginError(where + "registering '" + name + "' failed: an unknown exception");
  }
}

std::vector<LoadedPlugin> LoadedPlugins() {
  Loaded& l = TheLoaded();
  const std::lock_guard<std::mutex> lock(l.mutex);
  return l.plugins;
}

}  // namespace jb
