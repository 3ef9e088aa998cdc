// Diagram::replace_block: a block re-created with other parameter values takes the old one's
// place in the built diagram (same buffer slices, same state offset) when it declares the same
// structure; otherwise the diagram is left as it was.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <utility>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "support/cli.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

std::string quickstart() {
  std::string text = read_text(source_path("scenarios/quickstart.toml"));
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"t_end = 0.2 ", "t_end = 0.02"},
        {"t_from = 0.1 ", "t_from = 0.01"}}) {
    const auto pos = text.find(from);
    REQUIRE(pos != std::string::npos);
    text.replace(pos, from.size(), to);
  }
  return text;
}

double rms(const RunResult& r) {
  for (const auto& m : r.metrics) {
    if (m.name == "rms_error") return m.value;
  }
  FAIL("no rms_error");
  return 0.0;
}

}  // namespace

TEST_CASE("diagram: replace_block swaps a re-parameterised block into the built diagram") {
  const std::string text = quickstart();
  Scenario sc = parse_scenario(text, "q.toml");
  auto d = Diagram::build(sc);
  const int stage = d->find("stage");
  REQUIRE(stage >= 0);
  const Block* before = &d->block(stage);
  const double* y = before->outputs()[0].data;
  const double* u = before->inputs()[0].data;
  const int offset = before->state_offset();

  BlockEntry& entry = sc.blocks[static_cast<std::size_t>(stage)];
  REQUIRE(apply_parameter_override(entry, "stage.wn=3000.0"));
  REQUIRE(d->replace_block(stage, entry));
  const Block& after = d->block(stage);
  CHECK(&after != before);
  CHECK(after.outputs()[0].data == y);
  CHECK(after.inputs()[0].data == u);
  CHECK(after.state_offset() == offset);
  CHECK(d->nodes()[static_cast<std::size_t>(stage)].entry == &entry);

  // The patched diagram runs exactly as a diagram built with the override.
  Simulator patched(*d, sc);
  const RunResult a = patched.run(nullptr);
  const Scenario ref_sc = parse_scenario(text, "q.toml", {"stage.wn=3000.0"});
  auto ref = Diagram::build(ref_sc);
  Simulator fresh(*ref, ref_sc);
  const RunResult b = fresh.run(nullptr);
  REQUIRE(a.status == RunResult::Status::kCompleted);
  CHECK(std::isfinite(rms(a)));
  CHECK(rms(a) == rms(b));
  CHECK(a.stats.instants == b.stats.instants);
}

TEST_CASE("diagram: replace_block refuses a different structure and reports bad values") {
  Scenario sc = parse_scenario(quickstart(), "q.toml");
  auto d = Diagram::build(sc);
  const int err = d->find("err");
  const int stage = d->find("stage");
  const Block* err_block = &d->block(err);
  const Block* stage_block = &d->block(stage);

  // Another period: another rate, rate group and log axis — the diagram must be rebuilt.
  BlockEntry& e = sc.blocks[static_cast<std::size_t>(err)];
  REQUIRE(apply_parameter_override(e, "err.period=1e-4"));
  CHECK_FALSE(d->replace_block(err, e));
  CHECK(&d->block(err) == err_block);

  // A value out of range: build()'s message, at the override.
  BlockEntry& s = sc.blocks[static_cast<std::size_t>(stage)];
  REQUIRE(apply_parameter_override(s, "stage.zeta=-1.0"));
  try {
    d->replace_block(stage, s);
    FAIL("a negative zeta was accepted");
  } catch (const ScenarioError& ex) {
    CHECK(ex.where().file == "--set stage.zeta=-1.0");
    CHECK(std::string(ex.what()).find("parameter 'zeta'") != std::string::npos);
  }
  CHECK(&d->block(stage) == stage_block);

  // A value of the wrong kind: parse_scenario's message; not a parameter: not applied.
  CHECK_THROWS_WITH_AS(apply_parameter_override(s, "stage.zeta=\"high\""),
                       doctest::Contains("must be a number, got a string"), ScenarioError);
  CHECK_FALSE(apply_parameter_override(s, "stage.bogus=1.0"));
  CHECK_FALSE(apply_parameter_override(s, "stage.type=\"math.gain\""));
  CHECK_FALSE(apply_parameter_override(s, "pid.kp=1.0"));
}
