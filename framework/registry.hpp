// The block registry: type name → description + factory.
//
// Each block's .cpp registers it with `PZ_REGISTER_BLOCK(Class)`, which needs
// `static BlockDescription Class::description()` and a constructor `Class(const BlockArgs&)`.
// The blocks library is linked as an OBJECT library so no registration is dropped.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/block.hpp"

namespace piezosim {

class BlockRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Block>(const BlockArgs&)>;
  struct Entry {
    BlockDescription description;
    Factory factory;
  };

  /// The process-wide registry.
  static BlockRegistry& instance();

  /// Adds a type compiled against piezosim `version`. @throws Error if the type name is taken
  /// or malformed (built-in blocks); inside a plugin load, problems are collected instead.
  void add(BlockDescription description, Factory factory, const char* version = PIEZOSIM_VERSION);

  /// What happened while a plugin's registrations ran (framework/plugin.cpp).
  struct PluginReport {
    int registered = 0;
    std::string version_mismatch;  ///< the other version, when a block was built against one
    std::string error;             ///< a duplicate or malformed type name
  };
  void begin_plugin(const std::string& path);
  PluginReport end_plugin();
  /// nullptr when unknown.
  const Entry* find(const std::string& type) const;
  /// All entries, sorted by type name.
  std::vector<const Entry*> sorted() const;
  /// The registered type name closest to `type` (edit distance), or "" when none is close.
  std::string nearest(const std::string& type) const;

 private:
  std::vector<std::unique_ptr<Entry>> entries_;
  bool loading_plugin_ = false;
  std::string plugin_path_;
  PluginReport plugin_report_;
};

/// Edit distance used for "did you mean …" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate closest to `word`, or "" when none is within a plausible distance.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

namespace internal {
template <typename T>
struct Registrar {
  // The version is the one the registering code was compiled with: a plugin built against
  // another release is refused by the registry instead of being run with a mismatched ABI.
  Registrar() {
    BlockRegistry::instance().add(
        T::description(), [](const BlockArgs& args) { return std::unique_ptr<Block>(new T(args)); },
        PIEZOSIM_VERSION);
  }
};
}  // namespace internal

}  // namespace piezosim

#define PZ_REGISTER_BLOCK_CAT2(a, b) a##b
#define PZ_REGISTER_BLOCK_CAT(a, b) PZ_REGISTER_BLOCK_CAT2(a, b)
/// Registers block class `T` (one line in the block's .cpp, at namespace scope).
#define PZ_REGISTER_BLOCK(T)                                                               \
  namespace {                                                                              \
  const ::piezosim::internal::Registrar<T> PZ_REGISTER_BLOCK_CAT(pz_registrar_, __LINE__); \
  }
