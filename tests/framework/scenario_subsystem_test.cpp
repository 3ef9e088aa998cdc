// Subsystems (issue #12): a [[block]] of type "subsystem" includes a file whose blocks join the
// scenario under dotted names; the parent wires only its exposed ports; errors inside name the
// chain of includes.
#include <doctest/doctest.h>

#include <string>

#include "framework/diagram.hpp"
#include "framework/scenario.hpp"
#include "support/cli.hpp"

namespace {

using namespace piezosim;
using piezosim::testing::TempDir;

// One loop: a discrete PID with a feedforward gain around a second-order stage. `r` drives two
// inner inputs, `y` is the stage.
const std::string kAxis = R"([ports]
inputs  = { r = ["pid.r", "ff.u"] }
outputs = { y = "stage.y", u = "pid.u" }

[[block]]
name = "pid"
type = "control.pid"
period = 1e-4
kp = 1.0

[[block]]
name = "ff"
type = "math.gain"
gain = 0.5

[[block]]
name = "drive"
type = "math.sum"
signs = "++"

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2000.0
zeta = 0.5

[connections]
pid.y = "stage.y"
drive.u1 = "pid.u"
drive.u2 = "ff.y"
stage.u = "drive.y"
)";

std::string scenario(const std::string& blocks, const std::string& connections,
                     const std::string& log = "") {
  return "[simulation]\nt_end = 0.01\n\n[[block]]\nname = \"ref\"\ntype = \"trajectory.step\"\n\n" +
         blocks + "\n[connections]\n" + connections + "\n" + log;
}

const std::string kTwoAxes = scenario(
    "[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n\n"
    "[[block]]\nname = \"y\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n"
    "set = { \"pid.kp\" = 2.5, \"stage.wn\" = 3000.0 }\n",
    "x.r = \"ref.y\"\ny.r = \"ref.y\"\n");

/// A folder with models/axis.toml (or other files) and the scenario; parses the scenario.
struct Files {
  TempDir dir;
  std::string path;
  Files(const std::string& text, const std::string& axis = kAxis) {
    std::filesystem::create_directories(dir.file("models"));
    dir.write("models/axis.toml", axis);
    path = dir.write("scenario.toml", text);
  }
  Scenario load(const std::vector<std::string>& overrides = {}) const {
    return load_scenario(path, overrides);
  }
  /// The message of the ScenarioError that loading and building throws ("" when none).
  std::string error(const std::vector<std::string>& overrides = {}) const {
    try {
      const Scenario sc = load(overrides);
      Diagram::build(sc);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
};

const Connection* driver_of(const Scenario& sc, const std::string& input) {
  for (const auto& c : sc.connections) {
    if (c.input.str() == input) return &c;
  }
  return nullptr;
}

double number(const Scenario& sc, const std::string& block, const std::string& param) {
  const BlockEntry* b = sc.find_block(block);
  REQUIRE(b != nullptr);
  return b->params.number(param);
}

}  // namespace

TEST_CASE("subsystem: inner blocks get dotted names, exposed inputs fan out to inner inputs") {
  const Files f(kTwoAxes);
  const Scenario sc = f.load();
  std::vector<std::string> names;
  for (const auto& b : sc.blocks) names.push_back(b.name);
  CHECK(names == std::vector<std::string>{"ref", "x.pid", "x.ff", "x.drive", "x.stage", "y.pid",
                                          "y.ff", "y.drive", "y.stage"});
  // x.r drives both inner inputs of r; the inner connections are renamed.
  REQUIRE(driver_of(sc, "x.pid.r") != nullptr);
  CHECK(driver_of(sc, "x.pid.r")->output.str() == "ref.y");
  REQUIRE(driver_of(sc, "x.ff.u") != nullptr);
  CHECK(driver_of(sc, "x.ff.u")->output.str() == "ref.y");
  REQUIRE(driver_of(sc, "y.stage.u") != nullptr);
  CHECK(driver_of(sc, "y.stage.u")->output.str() == "y.drive.y");
  CHECK(sc.connections.size() == 2 * (4 + 2));
  REQUIRE(sc.subsystems.size() == 2);
  CHECK(sc.subsystems[1].name == "y");
  CHECK(sc.subsystems[1].outputs.at("y").str() == "y.stage.y");
  const auto d = Diagram::build(sc);
  CHECK(d->size() == 9);
  CHECK(d->state_size() == 4);
}

TEST_CASE("subsystem: set overrides inner parameters, --set with the dotted name overrides both") {
  const Files f(kTwoAxes);
  const Scenario sc = f.load();
  CHECK(number(sc, "x.pid", "kp") == 1.0);
  CHECK(number(sc, "y.pid", "kp") == 2.5);
  CHECK(number(sc, "y.stage", "wn") == 3000.0);
  const Scenario over = f.load({"y.pid.kp=7.5", "x.stage.wn=1500"});
  CHECK(number(over, "y.pid", "kp") == 7.5);
  CHECK(number(over, "x.stage", "wn") == 1500.0);
  CHECK(number(over, "y.stage", "wn") == 3000.0);
  // The run file's /scenario records the override in the subsystem's `set`.
  CHECK(over.text_as_run.find("'pid.kp' = 7.5") != std::string::npos);
  // A value of the wrong kind is located at the override.
  const std::string e = f.error({"y.pid.kp=\"big\""});
  CHECK(e.find("--set y.pid.kp=\"big\"") == 0);
  CHECK(e.find("parameter 'kp' of block 'y.pid' must be a number") != std::string::npos);
}

TEST_CASE("subsystem: a file that includes itself is refused with the chain") {
  SUBCASE("directly") {
    const Files f(kTwoAxes, kAxis +
                                "\n[[block]]\nname = \"again\"\ntype = \"subsystem\"\n"
                                "file = \"axis.toml\"\n");
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find("includes itself") != std::string::npos);
    CHECK(e.find("scenario.toml → " + f.dir.file("models/axis.toml") + " → " +
                 f.dir.file("models/axis.toml")) != std::string::npos);
  }
  SUBCASE("through another file") {
    Files f(kTwoAxes, kAxis +
                          "\n[[block]]\nname = \"inner\"\ntype = \"subsystem\"\n"
                          "file = \"other.toml\"\n");
    f.dir.write("models/other.toml",
                "[[block]]\nname = \"back\"\ntype = \"subsystem\"\nfile = \"axis.toml\"\n");
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find("includes itself") != std::string::npos);
    CHECK(e.find("axis.toml → " + f.dir.file("models/other.toml") + " → " +
                 f.dir.file("models/axis.toml")) != std::string::npos);
    // Located at the `file` of the including block, in other.toml, behind its chain.
    CHECK(e.find(f.dir.file("models/other.toml") + ":4:8: error:") != std::string::npos);
  }
}

TEST_CASE("subsystem: [simulation], [solver], [log], [sweep] in a subsystem file are refused") {
  for (const std::string table : {"simulation", "solver", "log", "sweep"}) {
    CAPTURE(table);
    const Files f(kTwoAxes, "[" + table + "]\n" + kAxis);
    const std::string e = f.error();
    CHECK(e.find("[" + table + "] in subsystem file") != std::string::npos);
    CHECK(e.find("a subsystem holds only [ports], [[block]]s, [connections] and plugins") !=
          std::string::npos);
  }
}

TEST_CASE("subsystem: an inner port wired from outside is refused, listing the exposed ones") {
  SUBCASE("an inner input") {
    const Files f(
        scenario("[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n",
                 "x.r = \"ref.y\"\nx.pid.y = \"ref.y\"\n"));
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find("'x.pid.y' is inside subsystem 'x'") != std::string::npos);
    CHECK(e.find("exposed inputs: r") != std::string::npos);
  }
  SUBCASE("an inner output") {
    const Files f(scenario(
        "[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = "
        "\"models/axis.toml\"\n\n[[block]]\nname = \"g\"\ntype = \"math.gain\"\ngain = 1.0\n",
        "x.r = \"ref.y\"\ng.u = \"x.drive.y\"\n"));
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find("'x.drive.y' is inside subsystem 'x'") != std::string::npos);
    CHECK(e.find("exposed outputs: u, y") != std::string::npos);
  }
  SUBCASE("a port the subsystem does not expose") {
    const Files f(
        scenario("[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n",
                 "x.rr = \"ref.y\"\n"));
    const std::string e = f.error();
    CHECK(e.find("has no exposed input 'rr'") != std::string::npos);
    CHECK(e.find("did you mean 'r'?") != std::string::npos);
  }
}

TEST_CASE("subsystem: an exposed input left unwired is named, to be wired where it is used") {
  SUBCASE("in the scenario") {
    const Files f(scenario(
        "[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n", ""));
    const std::string e = f.error();
    CAPTURE(e);
    // At x's [[block]] (line 8 of the scenario), naming the exposed port, not the inner input.
    CHECK(e.find(f.path + ":8:") == 0);
    CHECK(e.find("exposed input 'x.r' of subsystem 'x'") != std::string::npos);
    CHECK(e.find("add `x.r = \"block.port\"`") != std::string::npos);
    CHECK(e.find("add `x.pid.r") == std::string::npos);
  }
  const std::string xy = R"([ports]
inputs = { r = ["a.r"] }

[[block]]
name = "a"
type = "subsystem"
file = "axis.toml"

[[block]]
name = "b"
type = "subsystem"
file = "axis.toml"
)";
  SUBCASE("nested: the outermost exposed input the parent leaves unwired") {
    Files f(scenario("[[block]]\nname = \"xy\"\ntype = \"subsystem\"\nfile = \"models/xy.toml\"\n",
                     ""));
    f.dir.write("models/xy.toml", xy + "[connections]\nb.r = \"a.y\"\n");
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find("exposed input 'xy.r' of subsystem 'xy'") != std::string::npos);
    CHECK(e.find("add `xy.r = \"block.port\"`") != std::string::npos);
  }
  SUBCASE("nested: an inner subsystem's input that its including file neither wires nor exposes") {
    Files f(scenario("[[block]]\nname = \"xy\"\ntype = \"subsystem\"\nfile = \"models/xy.toml\"\n",
                     "xy.r = \"ref.y\"\n"));
    f.dir.write("models/xy.toml", xy);
    const std::string e = f.error();
    CAPTURE(e);
    // At b's [[block]] in xy.toml (line 9), reached from the scenario's line 11.
    CHECK(e.find(f.path + ":11 → " + f.dir.file("models/xy.toml") + ":9:") == 0);
    CHECK(e.find("exposed input 'xy.b.r' of subsystem 'xy.b'") != std::string::npos);
    CHECK(e.find("add `b.r = \"block.port\"`") != std::string::npos);
  }
}

TEST_CASE("subsystem: an error inside names the subsystem file's line:column and the chain") {
  std::string axis = kAxis;
  axis.replace(axis.find("kp = 1.0"), 8, "kpp = 1.0");
  const Files f(kTwoAxes, axis);
  const std::string e = f.error();
  CAPTURE(e);
  // scenario.toml line 11 is x's `file = …`; kpp is on line 9, column 1 of axis.toml.
  CHECK(e.find(f.path + ":11 → " + f.dir.file("models/axis.toml") + ":9:1: error:") == 0);
  CHECK(e.find("unknown parameter 'kpp' for block 'x.pid'") != std::string::npos);
}

TEST_CASE("subsystem: a bad `set` target is an error at the set entry") {
  const auto with_set = [](const std::string& set) {
    return scenario(
        "[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n"
        "set = { " +
            set + " }\n",
        "x.r = \"ref.y\"\n");
  };
  SUBCASE("no such block") {
    const Files f(with_set("\"pdi.kp\" = 2.0"));
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find(f.path + ":12:") == 0);
    CHECK(e.find("has no block named 'pdi'") != std::string::npos);
    CHECK(e.find("did you mean 'pid.kp'?") != std::string::npos);
  }
  SUBCASE("no such parameter") {
    const Files f(with_set("\"pid.kpp\" = 2.0"));
    const std::string e = f.error();
    CAPTURE(e);
    CHECK(e.find(f.path + ":12:") == 0);
    CHECK(e.find("unknown parameter 'kpp' for block 'x.pid'") != std::string::npos);
  }
  SUBCASE("not block.param") {
    const Files f(with_set("kp = 2.0"));
    CHECK(f.error().find("'kp' is not block.param") != std::string::npos);
  }
  SUBCASE("a value of the wrong kind") {
    const Files f(with_set("\"pid.kp\" = \"two\""));
    const std::string e = f.error();
    CHECK(e.find(f.path + ":12:") == 0);
    CHECK(e.find("parameter 'kp' of block 'x.pid' must be a number") != std::string::npos);
  }
}

TEST_CASE("subsystem: subsystems nest, names and ports pass through every level") {
  Files f(
      scenario("[[block]]\nname = \"xy\"\ntype = \"subsystem\"\nfile = \"models/xy.toml\"\n"
               "set = { \"b.pid.kp\" = 4.0 }\n",
               "xy.r = \"ref.y\"\n"));
  f.dir.write("models/xy.toml", R"([ports]
inputs = { r = ["a.r", "b.r"] }
outputs = { ya = "a.y", yb = "b.y" }

[[block]]
name = "a"
type = "subsystem"
file = "axis.toml"

[[block]]
name = "b"
type = "subsystem"
file = "axis.toml"
)");
  const Scenario sc = f.load({"xy.a.pid.kp=3.0"});
  CHECK(number(sc, "xy.a.pid", "kp") == 3.0);
  CHECK(number(sc, "xy.b.pid", "kp") == 4.0);
  REQUIRE(driver_of(sc, "xy.b.ff.u") != nullptr);
  CHECK(driver_of(sc, "xy.b.ff.u")->output.str() == "ref.y");
  REQUIRE(sc.find_subsystem("xy") != nullptr);
  CHECK(sc.find_subsystem("xy")->outputs.at("yb").str() == "xy.b.stage.y");
  CHECK(Diagram::build(sc)->size() == 9);
}

TEST_CASE("subsystem: [log] names exposed outputs by the subsystem's name") {
  const Files f(scenario(
      "[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n",
      "x.r = \"ref.y\"\n", "[log]\nsignals = [\"x.y\", \"x.pid.u\", \"x.stage.y\", \"x.u\"]\n"));
  const Scenario sc = f.load();
  // The engine logs the inner outputs once each; the log file names them as listed.
  std::vector<std::string> logged;
  for (const auto& s : sc.log.signals) logged.push_back(s.str());
  CHECK(logged == std::vector<std::string>{"x.pid.u", "x.stage.y"});
  REQUIRE(sc.log.aliases.size() == 2);
  CHECK(sc.log.aliases[0].inner.str() == "x.stage.y");
  CHECK(sc.log.aliases[0].subsystem == "x");
  CHECK(sc.log.aliases[0].port == "y");
  CHECK(sc.log.aliases[0].inner_listed);

  const Files bad(
      scenario("[[block]]\nname = \"x\"\ntype = \"subsystem\"\nfile = \"models/axis.toml\"\n",
               "x.r = \"ref.y\"\n", "[log]\nsignals = [\"x.z\"]\n"));
  const std::string e = bad.error();
  CHECK(e.find("subsystem 'x'") != std::string::npos);
  CHECK(e.find("has no exposed output 'z'") != std::string::npos);
}
