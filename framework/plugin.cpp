#include "framework/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>

#include "framework/plugin_abi.hpp"
#include "framework/plugin_registry.hpp"
#include "framework/registry.hpp"

namespace piezosim {

namespace {

struct PluginState {
  std::vector<std::string> loaded;  ///< canonical paths, in load order
  bool allowed = true;
  /// The plugin whose initialisers run (during dlopen), for plugin_registration_error().
  bool loading = false;
  std::string loading_path;
  SourceLocation loading_where;
};

PluginState& state() {
  static PluginState s;
  return s;
}

/// A shared library on Linux is an ELF file: its first four bytes are 0x7f 'E' 'L' 'F'. Checked
/// before dlopen(), whose message for a text file ("invalid ELF header") names no remedy.
bool has_elf_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, sizeof magic);
  return in.gcount() == 4 && magic[0] == '\x7f' && magic[1] == 'E' && magic[2] == 'L' &&
         magic[3] == 'F';
}

/// The message of the exception being handled (in a catch block or a terminate handler).
std::string current_exception_text() {
  const std::exception_ptr e = std::current_exception();
  if (!e) return "std::terminate was called while its initialisers ran";
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

}  // namespace

std::optional<ScenarioError> plugin_registration_error() {
  const PluginState& s = state();
  if (!s.loading) return std::nullopt;
  return ScenarioError(
      s.loading_where,
      "plugin '" + s.loading_path + "': a block registration threw: " + current_exception_text(),
      "fix the block's description() (its names, ports and parameters) and rebuild the plugin");
}

void set_plugins_allowed(bool allowed) { state().allowed = allowed; }

std::vector<std::string> loaded_plugins() { return state().loaded; }

void load_plugin(const std::string& path, const SourceLocation& where) {
  std::vector<std::string>& loaded = state().loaded;
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  if (!state().allowed) {
    throw ScenarioError(where, "plugin '" + path + "' refused: --no-plugins is given",
                        "a plugin is native code that runs with your rights; drop --no-plugins "
                        "only for plugins you trust (docs/custom-blocks.md)");
  }
  if (std::find(loaded.begin(), loaded.end(), key) != loaded.end()) return;
  if (!std::filesystem::exists(key)) {
    throw ScenarioError(where, "plugin '" + path + "' does not exist",
                        "build it first (see docs/custom-blocks.md); relative paths are relative "
                        "to the scenario's folder");
  }
  if (!std::filesystem::is_regular_file(key, ec) || !has_elf_header(key)) {
    throw ScenarioError(where, "plugin '" + path + "' is not a shared library (no ELF header)",
                        "name the .so that piezosim_add_plugin() built (docs/custom-blocks.md)");
  }
  BlockRegistry& registry = BlockRegistry::instance();
  registry.begin_plugin(key);
  // RTLD_NOW: an unresolved symbol (a plugin built against other headers) fails here, not in
  // the middle of a run. RTLD_LOCAL: two plugins may use the same helper names.
  state().loading = true;
  state().loading_path = path;
  state().loading_where = where;
  // glibc declares dlopen() noexcept, yet lets the exception of a static initialiser unwind out
  // of it; called through a pointer without noexcept, the catch below is not optimised away.
  // Where the exception cannot unwind, std::terminate runs instead, and the command line's
  // handler reports the same error (plugin_registration_error, framework/cli/main.cpp).
  void* (*const volatile open_library)(const char*, int) = dlopen;
  void* handle = nullptr;
  try {
    handle = open_library(key.c_str(), RTLD_NOW | RTLD_LOCAL);
  } catch (...) {
    const std::optional<ScenarioError> error = plugin_registration_error();  // loading: set
    state().loading = false;
    (void)registry.end_plugin();
    internal::discard_plugin_registrations();
    if (error) throw *error;
    throw;
  }
  state().loading = false;
  const BlockRegistry::PluginReport report = registry.end_plugin();
  // Registrations stay held back until every check passed: a refused plugin adds no type. The
  // library itself stays mapped (its initialisers ran; unloading it could run its destructors
  // on a half-registered state).
  struct Discard {
    bool keep = false;
    ~Discard() {
      if (!keep) internal::discard_plugin_registrations();
    }
  } discard;
  if (handle == nullptr) {
    const char* why = dlerror();
    throw ScenarioError(where,
                        "cannot load plugin '" + path + "': " + (why ? why : "unknown error"),
                        "rebuild the plugin against this installation of piezosim");
  }
  const void* entry = dlsym(handle, PIEZOSIM_PLUGIN_ENTRY_SYMBOL);
  if (entry == nullptr) {
    throw ScenarioError(where,
                        "plugin '" + path + "' has no piezosim entry point (symbol " +
                            PIEZOSIM_PLUGIN_ENTRY_SYMBOL + "): it is not a piezosim plugin",
                        "build it with piezosim_add_plugin() of find_package(piezosim), which "
                        "adds the entry point (docs/custom-blocks.md)");
  }
  const int abi = *static_cast<const int*>(entry);
  if (abi != PIEZOSIM_PLUGIN_ABI_VERSION) {
    throw ScenarioError(where,
                        "plugin '" + path + "' was built for plugin ABI " + std::to_string(abi) +
                            ", this piezosim " + PIEZOSIM_VERSION + " has plugin ABI " +
                            std::to_string(PIEZOSIM_PLUGIN_ABI_VERSION),
                        "rebuild the plugin against this installation (find_package(piezosim))");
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
  discard.keep = true;
  internal::commit_plugin_registrations();
  loaded.push_back(key);
}

}  // namespace piezosim
