#include "framework/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <set>

#include "framework/registry.hpp"

namespace piezosim {

void load_plugin(const std::string& path, const SourceLocation& where) {
  static std::set<std::string> loaded;
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  if (loaded.count(key) != 0) return;
  if (!std::filesystem::exists(key)) {
    throw ScenarioError(where, "plugin '" + path + "' does not exist",
                        "build it first (see docs/custom-blocks.md); relative paths are relative "
                        "to the scenario's folder");
  }
  BlockRegistry& registry = BlockRegistry::instance();
  registry.begin_plugin(key);
  // RTLD_NOW: an unresolved symbol (a plugin built against other headers) fails here, not in
  // the middle of a run. RTLD_LOCAL: two plugins may use the same helper names.
  void* handle = dlopen(key.c_str(), RTLD_NOW | RTLD_LOCAL);
  const BlockRegistry::PluginReport report = registry.end_plugin();
  if (handle == nullptr) {
    const char* why = dlerror();
    throw ScenarioError(where,
                        "cannot load plugin '" + path + "': " + (why ? why : "unknown error"),
                        "rebuild the plugin against this installation of piezosim");
  }
  if (!report.version_mismatch.empty()) {
    throw ScenarioError(where,
                        "plugin '" + path + "' was built against piezosim " +
                            report.version_mismatch + ", this is " + PIEZOSIM_VERSION,
                        "rebuild the plugin against this installation (find_package(piezosim))");
  }
  if (!report.error.empty()) {
    throw ScenarioError(where, "plugin '" + path + "': " + report.error,
                        "rename the plugin's block type: types are unique across plugins");
  }
  if (report.registered == 0) {
    throw ScenarioError(where, "plugin '" + path + "' registers no block types",
                        "each block's .cpp needs a PZ_REGISTER_BLOCK(ClassName) line");
  }
  loaded.insert(key);
}

}  // namespace piezosim
