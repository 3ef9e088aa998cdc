// Optional inputs (issue #12): an input declared optional may be left unconnected and then
// reads its default (0 unless the block says otherwise), with its declared width (1 if the
// width is inferred); connected, it reads its driver like any input. An unconnected required
// input stays an error that names it.
#include <doctest/doctest.h>

#include <string>

#include "framework/block_docs.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/registry.hpp"
#include "framework/scenario.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// y = u + d + Σ bias: u required, d optional (default 0), bias optional of width 3 (default
/// 0.25 each), gain optional of inferred width (default 2, multiplies everything).
class OptionalInputs : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.optional_inputs", "test block: y = gain·(u + d + Σ bias)"}
        .input("u", 1, "", "required")
        .optional_input("d", 1, "", "a disturbance")
        .optional_input("bias", 3, "", "three biases", 0.25)
        .optional_input("gain", kInferredWidth, "", "a gain", 2.0)
        .output("y", 1, "", "gain·(u + d + Σ bias)");
  }
  explicit OptionalInputs(const BlockArgs& args) : Block(args) {}
  void finalize_widths() override {}  // y has a fixed width
  void output(const Context&) const override {
    double sum = in(0)[0] + in(1)[0];
    for (int k = 0; k < in_width(2); ++k) sum += in(2)[k];
    out(0)[0] = in(3)[0] * sum;
  }
  /// For the test: what the block sees of its ports.
  bool connected(int port) const { return input_connected(port); }
};
PZ_REGISTER_BLOCK(OptionalInputs);

std::string scenario(const std::string& connections) {
  return R"(
[simulation]
t_end = 0.001
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.5
[[block]]
name = "three"
type = "trajectory.constant"
value = [1.0, 2.0, 4.0]
[[block]]
name = "dut"
type = "testing.optional_inputs"
[connections]
)" + connections;
}

double y_of(testing::ScenarioRun& run) { return run.block("dut").outputs()[0].data[0]; }

}  // namespace

TEST_CASE("optional inputs: unconnected, each reads its default with its declared width") {
  auto run = testing::run_text(scenario("dut.u = \"one.y\"\n"));
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  const Block& dut = run->block("dut");
  const auto& dut_block = dynamic_cast<const OptionalInputs&>(dut);
  CHECK(dut_block.connected(0));
  CHECK_FALSE(dut_block.connected(1));
  CHECK_FALSE(dut_block.connected(2));
  CHECK_FALSE(dut_block.connected(3));
  CHECK(dut.inputs()[1].width == 1);
  CHECK(dut.inputs()[2].width == 3);
  CHECK(dut.inputs()[3].width == 1);  // inferred, nothing to infer it from: one value
  for (int k = 0; k < 3; ++k) CHECK(dut.inputs()[2].data[k] == 0.25);
  CHECK(dut.inputs()[1].data[0] == 0.0);
  CHECK(dut.inputs()[3].data[0] == 2.0);
  CHECK(y_of(*run) == 2.0 * (1.5 + 0.0 + 0.75));
}

TEST_CASE("optional inputs: connected, they read their drivers") {
  auto run =
      testing::run_text(scenario("dut.u = \"one.y\"\ndut.d = \"one.y\"\ndut.bias = \"three.y\"\n"
                                 "dut.gain = \"one.y\"\n"));
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  const Block& dut = run->block("dut");
  for (int p = 0; p < 4; ++p) CHECK(dut.inputs()[static_cast<std::size_t>(p)].connected);
  CHECK(y_of(*run) == 1.5 * (1.5 + 1.5 + 7.0));
}

TEST_CASE("optional inputs: a required input left unconnected is still an error naming it") {
  const Scenario sc = parse_scenario(scenario("dut.d = \"one.y\"\n"), "required.toml");
  std::string message;
  try {
    Diagram::build(sc);
  } catch (const ScenarioError& e) {
    message = e.what();
  }
  CHECK(message.find("input 'dut.u' is not connected") != std::string::npos);
  CHECK(message.find("dut.d") == std::string::npos);
}

TEST_CASE("optional inputs: a connected optional input of wrong width is a width mismatch") {
  const Scenario sc =
      parse_scenario(scenario("dut.u = \"one.y\"\ndut.bias = \"one.y\"\n"), "width.toml");
  CHECK_THROWS_WITH_AS(Diagram::build(sc), doctest::Contains("width mismatch"), ScenarioError);
}

TEST_CASE("optional inputs: describe shows which inputs are optional and their defaults") {
  const std::string text = describe_text(OptionalInputs::description());
  CHECK(text.find("  u  [-]  width 1, direct feedthrough\n") != std::string::npos);
  CHECK(text.find("  d  [-]  width 1, direct feedthrough, optional, default 0.0\n") !=
        std::string::npos);
  CHECK(text.find("  bias  [-]  width 3, direct feedthrough, optional, default 0.25\n") !=
        std::string::npos);
  CHECK(text.find("  gain  [-]  width inferred, direct feedthrough, optional, default 2.0\n") !=
        std::string::npos);
}
