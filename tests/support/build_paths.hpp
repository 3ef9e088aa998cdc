// Where the build put the CLI, the test plugins and the source tree, read at run time.
//
// tests/CMakeLists.txt writes build_paths.txt beside the test and benchmark programs. Compiling
// these paths in as macros instead put the clone's own path on every test object's command
// line, so ccache missed every test object in each fresh clone.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

namespace piezosim::testing {

struct BuildPaths {
  std::string source_dir;  ///< the checkout
  std::string binary_dir;  ///< the build folder (build/<preset>)
  std::string cli;         ///< the piezosim executable
  std::string plugin_dir;  ///< the test plugins (tests/data/plugins/faults/ built)
};

/// The paths of build_paths.txt (lines `key=value`) in the running program's folder.
inline const BuildPaths& build_paths() {
  static const BuildPaths paths = [] {
    const auto file =
        std::filesystem::read_symlink("/proc/self/exe").parent_path() / "build_paths.txt";
    std::ifstream in(file);
    if (!in) {
      throw std::runtime_error(file.string() +
                               ": missing; the build writes it (tests/CMakeLists.txt): rebuild");
    }
    std::map<std::string, std::string> values;
    for (std::string line; std::getline(in, line);) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) values[line.substr(0, eq)] = line.substr(eq + 1);
    }
    const auto get = [&](const std::string& key) {
      const auto it = values.find(key);
      if (it == values.end() || it->second.empty()) {
        throw std::runtime_error(file.string() + ": no " + key + "; rebuild");
      }
      return it->second;
    };
    return BuildPaths{get("source_dir"), get("binary_dir"), get("cli"), get("plugin_dir")};
  }();
  return paths;
}

inline const std::string& cli_path() { return build_paths().cli; }

inline std::string source_path(const std::string& rel) {
  return build_paths().source_dir + "/" + rel;
}

}  // namespace piezosim::testing
