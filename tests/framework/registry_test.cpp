#include "framework/registry.hpp"

#include <doctest/doctest.h>

#include <memory>
#include <string>

using piezosim::BlockDescription;
using piezosim::BlockRegistry;
using piezosim::edit_distance;
using piezosim::nearest_name;

namespace {

BlockRegistry::Factory no_factory() {
  return [](const piezosim::BlockArgs&) { return std::unique_ptr<piezosim::Block>(); };
}

}  // namespace

TEST_CASE("BlockRegistry: find, sorted and nearest on a registry of its own") {
  BlockRegistry registry;
  registry.add(BlockDescription{"plant.second_order", "second-order plant"}, no_factory());
  registry.add(BlockDescription{"math.gain", "y = k u"}, no_factory());
  registry.add(BlockDescription{"trajectory.sine", "a sine"}, no_factory());

  const BlockRegistry::Entry* gain = registry.find("math.gain");
  REQUIRE(gain != nullptr);
  CHECK(gain->description.doc == "y = k u");
  CHECK(registry.find("math.gai") == nullptr);
  CHECK(registry.find("gain") == nullptr);

  const auto sorted = registry.sorted();
  REQUIRE(sorted.size() == 3);
  CHECK(sorted[0]->description.type == "math.gain");
  CHECK(sorted[1]->description.type == "plant.second_order");
  CHECK(sorted[2]->description.type == "trajectory.sine");

  CHECK(registry.nearest("trajectory.sin") == "trajectory.sine");
  CHECK(registry.nearest("math.gian") == "math.gain");
  CHECK(registry.nearest("second_order") == "plant.second_order");  // family left out
  CHECK(registry.nearest("control.pid") == "");
}

TEST_CASE("BlockRegistry: a duplicate or malformed type name throws outside a plugin") {
  BlockRegistry registry;
  registry.add(BlockDescription{"math.gain", "y = k u"}, no_factory());
  CHECK_THROWS_WITH_AS(
      registry.add(BlockDescription{"math.gain", "again"}, no_factory()),
      "BlockRegistry::add: block type 'math.gain' is already registered by piezosim itself "
      "(a built-in block)",
      piezosim::Error);
  for (const char* bad : {"gain", ".gain", "math."}) {
    CAPTURE(bad);
    const std::string expected =
        "BlockRegistry::add: type name '" + std::string(bad) + "' is not '<family>.<name>'";
    CHECK_THROWS_WITH_AS(registry.add(BlockDescription{bad, "bad"}, no_factory()), expected.c_str(),
                         piezosim::Error);
  }
  CHECK(registry.sorted().size() == 1);
}

TEST_CASE("BlockRegistry: inside a plugin load, problems are collected, not thrown") {
  BlockRegistry registry;
  registry.add(BlockDescription{"math.gain", "y = k u"}, no_factory());
  registry.begin_plugin("libdemo.so");
  registry.add(BlockDescription{"demo.one", "one"}, no_factory());
  registry.add(BlockDescription{"demo.two", "two"}, no_factory());
  CHECK_NOTHROW(registry.add(BlockDescription{"math.gain", "dup"}, no_factory()));
  const BlockRegistry::PluginReport report = registry.end_plugin();
  CHECK(report.registered == 2);
  CHECK(report.error ==
        "block type 'math.gain' is already registered by piezosim itself (a built-in block)");
  CHECK(report.version_mismatch.empty());
  // The registrations of a plugin load are held back until the loader accepts the plugin
  // (framework/plugin_registry.hpp): a refused plugin adds no type.
  CHECK(registry.find("demo.two") == nullptr);
  CHECK(registry.find("math.gain")->description.doc == "y = k u");

  registry.begin_plugin("libold.so");
  registry.add(BlockDescription{"old.block", "old"}, no_factory(), "0.0.1-other");
  const BlockRegistry::PluginReport old = registry.end_plugin();
  CHECK(old.registered == 0);
  CHECK(old.version_mismatch == "0.0.1-other");
  CHECK(registry.find("old.block") == nullptr);
  // After end_plugin, problems throw again.
  CHECK_THROWS_AS(registry.add(BlockDescription{"math.gain", "again"}, no_factory()),
                  piezosim::Error);
}

TEST_CASE("edit_distance counts insertions, deletions and substitutions") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("", "ab") == 2);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("gain", "gian") == 2);
  CHECK(edit_distance("math.sum", "math.sum") == 0);
}

TEST_CASE("nearest_name accepts a third of the word's length in edits, at least 2") {
  const std::vector<std::string> keys = {"t_end", "solver", "log_period", "method"};
  CHECK(nearest_name("t_edn", keys) == "t_end");  // 2 edits, limit 2
  CHECK(nearest_name("metod", keys) == "method");
  CHECK(nearest_name("xyz", keys) == "");
  // 12 characters, 2 edits away; "lg_prd" is 4 deletions from log_period but 6 long: limit 2.
  CHECK(nearest_name("log_periodxx", keys) == "log_period");
  CHECK(nearest_name("lg_prd", keys) == "");
  CHECK(nearest_name("anything", {}) == "");
}
