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

  /// Adds a type. @throws Error if the type name is taken or malformed.
  void add(BlockDescription description, Factory factory);
  /// nullptr when unknown.
  const Entry* find(const std::string& type) const;
  /// All entries, sorted by type name.
  std::vector<const Entry*> sorted() const;
  /// The registered type name closest to `type` (edit distance), or "" when none is close.
  std::string nearest(const std::string& type) const;

 private:
  std::vector<std::unique_ptr<Entry>> entries_;
};

/// Edit distance used for "did you mean …" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate closest to `word`, or "" when none is within a plausible distance.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

namespace internal {
template <typename T>
struct Registrar {
  Registrar() {
    BlockRegistry::instance().add(T::description(), [](const BlockArgs& args) {
      return std::unique_ptr<Block>(new T(args));
    });
  }
};
}  // namespace internal

}  // namespace piezosim

#define PZ_REGISTER_BLOCK_CAT2(a, b) a##b
#define PZ_REGISTER_BLOCK_CAT(a, b) PZ_REGISTER_BLOCK_CAT2(a, b)
/// Registers block class `T` (one line in the block's .cpp, at namespace scope).
#define PZ_REGISTER_BLOCK(T)                                                          \
  namespace {                                                                         \
  const ::piezosim::internal::Registrar<T> PZ_REGISTER_BLOCK_CAT(pz_registrar_, __LINE__); \
  }
