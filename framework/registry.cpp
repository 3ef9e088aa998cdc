#include "framework/registry.hpp"

#include <algorithm>
#include <map>

#include "framework/plugin_registry.hpp"

namespace piezosim {

namespace {

/// The plugin side of the registry, kept here rather than in the class so that registry.hpp
/// (which every block and plugin compiles) keeps its layout: framework/plugin_registry.hpp.
struct PluginRegistrations {
  /// The registrations of the plugin being loaded, held back until load_plugin() accepts it.
  std::vector<BlockRegistry::Entry> pending;
  std::map<std::string, std::string> origin;  ///< type → the plugin that registered it
  std::string path;                           ///< of the plugin being loaded
};

PluginRegistrations& plugin_registrations() {
  static PluginRegistrations p;
  return p;
}

}  // namespace

void internal::commit_plugin_registrations() {
  PluginRegistrations& p = plugin_registrations();
  std::vector<BlockRegistry::Entry> pending = std::move(p.pending);
  p.pending.clear();
  for (auto& e : pending) {
    p.origin[e.description.type] = p.path;
    BlockRegistry::instance().add(std::move(e.description), std::move(e.factory));
  }
}

void internal::discard_plugin_registrations() { plugin_registrations().pending.clear(); }

BlockRegistry& BlockRegistry::instance() {
  static BlockRegistry registry;
  return registry;
}

void BlockRegistry::add(BlockDescription description, Factory factory, const char* version) {
  const std::string& type = description.type;
  const auto dot = type.find('.');
  std::string problem;
  if (dot == std::string::npos || dot == 0 || dot + 1 == type.size()) {
    problem = "type name '" + type + "' is not '<family>.<name>'";
  } else if (find(type) != nullptr) {
    const auto& origin = plugin_registrations().origin;
    const auto from = origin.find(type);
    problem = "block type '" + type + "' is already registered by " +
              (from != origin.end() ? "plugin '" + from->second + "'"
                                    : std::string("piezosim itself (a built-in block)"));
  } else if (loading_plugin_) {
    const auto& pending = plugin_registrations().pending;
    if (std::any_of(pending.begin(), pending.end(),
                    [&](const Entry& e) { return e.description.type == type; })) {
      problem = "block type '" + type + "' is registered twice";
    }
  }
  if (loading_plugin_) {
    // Never throw out of a plugin's static initialisers: collect, and let load_plugin report.
    if (std::string(version) != PIEZOSIM_VERSION) {
      plugin_report_.version_mismatch = version;
      return;
    }
    if (!problem.empty()) {
      plugin_report_.error = problem;
      return;
    }
    ++plugin_report_.registered;
    plugin_registrations().pending.push_back(Entry{std::move(description), std::move(factory)});
    return;
  }
  if (!problem.empty()) {
    throw Error("BlockRegistry::add: " + problem);
  }
  entries_.push_back(std::make_unique<Entry>(Entry{std::move(description), std::move(factory)}));
}

void BlockRegistry::begin_plugin(const std::string& path) {
  loading_plugin_ = true;
  plugin_path_ = path;
  plugin_report_ = PluginReport{};
  plugin_registrations().pending.clear();
  plugin_registrations().path = path;
}

BlockRegistry::PluginReport BlockRegistry::end_plugin() {
  loading_plugin_ = false;
  return plugin_report_;
}

const BlockRegistry::Entry* BlockRegistry::find(const std::string& type) const {
  for (const auto& e : entries_) {
    if (e->description.type == type) return e.get();
  }
  return nullptr;
}

std::vector<const BlockRegistry::Entry*> BlockRegistry::sorted() const {
  std::vector<const Entry*> out;
  for (const auto& e : entries_) out.push_back(e.get());
  std::sort(out.begin(), out.end(), [](const Entry* a, const Entry* b) {
    return a->description.type < b->description.type;
  });
  return out;
}

std::string BlockRegistry::nearest(const std::string& type) const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e->description.type);
  return nearest_name(type, names);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept up to a third of the word's length in edits (at least 2): "sine" → "trajectory.sine"
  // is not a typo, but "trajectory.sin" is.
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best_d <= limit) return best;
  // A bare name without its family ("second_order") still deserves a suggestion.
  for (const auto& c : candidates) {
    const auto dot = c.find('.');
    if (dot != std::string::npos && c.substr(dot + 1) == word) return c;
  }
  return {};
}

}  // namespace piezosim
