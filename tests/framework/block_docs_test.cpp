#include "framework/block_docs.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "framework/registry.hpp"

using piezosim::BlockDescription;
using piezosim::Param;

namespace {

/// Registered for blocks_markdown's optional-input and reads() marks.
class DocsOptionalDemo : public piezosim::Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.docs_optional_demo", "test block: y = u + d"}
        .input("u", 1, "", "input")
        .optional_input("d", 1, "", "a disturbance", 0.5)
        .output("y", 1, "", "u + d")
        .reads({"u", "d"});
  }
  explicit DocsOptionalDemo(const piezosim::BlockArgs& args) : Block(args) {}
  void output(const piezosim::Context&) const override { out(0)[0] = in(0)[0] + in(1)[0]; }
};
PZ_REGISTER_BLOCK(DocsOptionalDemo);

}  // namespace

TEST_CASE("describe_text: ports, then parameters with kind, unit, default and range") {
  BlockDescription d{"demo.gain", "Multiplies by k."};
  d.input("u", 1, "V", "drive voltage")
      .input("en", 1, "", "enable", false)
      .output("y", 2, "m", "displacement")
      .variadic_output("y%", "m", "one per channel")
      .param(Param::number("k", "m/V", "gain").positive().defaults_to(2.0))
      .param(Param::string("mode", "how").one_of({"a", "b"}).required());
  CHECK(piezosim::describe_text(d) ==
        "demo.gain — Multiplies by k.\n"
        "\n"
        "inputs:\n"
        "  u  [V]  width 1, direct feedthrough\n"
        "      drive voltage\n"
        "  en  [-]  width 1, no feedthrough\n"
        "      enable\n"
        "\n"
        "outputs:\n"
        "  y  [m]  width 2\n"
        "      displacement\n"
        "  y%  [m]  width inferred\n"
        "      one per channel\n"
        "\n"
        "parameters:\n"
        "  k  (number, m/V)  default: 2.0  range: > 0.0\n"
        "      gain\n"
        "  mode  (string, no unit)  default: required  range: one of: a, b\n"
        "      how\n");
}

TEST_CASE("describe_text: a block without ports or parameters says (none)") {
  const BlockDescription d{"demo.empty", "Nothing."};
  CHECK(piezosim::describe_text(d) ==
        "demo.empty — Nothing.\n\ninputs:\n  (none)\n\noutputs:\n  (none)\n\nparameters:\n"
        "  (none)\n");
}

TEST_CASE("block_list_text: one aligned line per registered type, sorted") {
  const std::string text = piezosim::block_list_text();
  const auto entries = piezosim::BlockRegistry::instance().sorted();
  REQUIRE(entries.size() > 1);
  std::size_t width = 0;
  for (const auto* e : entries) width = std::max(width, e->description.type.size());
  const auto& first = entries.front()->description;
  const std::string first_line =
      first.type + std::string(width + 2 - first.type.size(), ' ') + first.doc + "\n";
  CHECK(text.substr(0, first_line.size()) == first_line);
  CHECK(std::count(text.begin(), text.end(), '\n') == static_cast<long>(entries.size()));
  CHECK(text.find("\nplant.second_order ") != std::string::npos);
}

TEST_CASE("blocks_markdown: a row and a section per type, '|' escaped in docs") {
  const std::string md = piezosim::blocks_markdown();
  CHECK(md.rfind("# Block reference\n\n", 0) == 0);
  CHECK(md.find("| [`plant.second_order`](#plantsecond_order) | ") != std::string::npos);
  CHECK(md.find("\n## plant.second_order\n\n") != std::string::npos);
  CHECK(md.find("| name | kind | unit | default | range | description |\n") != std::string::npos);
}

TEST_CASE(
    "describe_text and blocks_markdown: optional inputs with their default, what outputs read") {
  BlockDescription d{"demo.supervisor", "Chooses a controller."};
  d.input("e", 1, "m", "tracking error")
      .optional_input("active", 1, "", "enable", 1.0)
      .input("u1", 1, "V", "first controller")
      .output("mode", 1, "", "which controller")
      .reads({"e"})
      .output("u", 1, "V", "the chosen controller's output")
      .reads({"u1"})
      .output("hold", 1, "", "reads nothing")
      .reads({})
      .output("all", 1, "", "reads every feedthrough input");
  const std::string text = piezosim::describe_text(d);
  CHECK(text.find("  e  [m]  width 1, direct feedthrough\n") != std::string::npos);
  CHECK(text.find("  active  [-]  width 1, direct feedthrough, optional, default 1.0\n") !=
        std::string::npos);
  CHECK(text.find("  mode  [-]  width 1, reads e\n") != std::string::npos);
  CHECK(text.find("  u  [V]  width 1, reads u1\n") != std::string::npos);
  CHECK(text.find("  hold  [-]  width 1, reads no input\n") != std::string::npos);
  CHECK(text.find("  all  [-]  width 1\n") != std::string::npos);
  CHECK_THROWS_AS(
      BlockDescription("demo.bad", "").input("u", 1, "", "").output("y", 1, "", "").reads({"v"}),
      std::logic_error);
  // docs/blocks.md marks the same in the port's description cell.
  const std::string md = piezosim::blocks_markdown();
  CHECK(md.find("| `d` | – | 1 | yes | *optional, default 0.5.* a disturbance |\n") !=
        std::string::npos);
  CHECK(md.find("| `y` | – | 1 | *reads u, d.* u + d |\n") != std::string::npos);
}
