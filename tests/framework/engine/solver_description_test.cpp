// The solver line of the run summary stays readable for big diagrams: the blocks advanced
// exactly are given as a count and the first few names, not all of them.
#include <doctest/doctest.h>

#include <string>

#include "support/run_scenario.hpp"

namespace {

std::string plants(int n) {
  std::string blocks, connections;
  for (int i = 0; i < n; ++i) {
    const std::string name = "p" + std::to_string(i);
    blocks += "[[block]]\nname = \"" + name +
              "\"\ntype = \"plant.second_order\"\nwn = 100.0\nzeta = 0.5\n";
    connections += "\"" + name + ".u\" = \"force.y\"\n";
  }
  return "[simulation]\nt_end = 0.01\n" + blocks +
         "[[block]]\nname = \"force\"\ntype = \"trajectory.constant\"\nvalue = 1.0\n"
         "[connections]\n" +
         connections;
}

}  // namespace

TEST_CASE("solver description: a few exactly discretised blocks are all named") {
  auto run = piezosim::testing::run_text(plants(3));
  const std::string d = run->simulator->solver_description();
  CHECK(d.find("exact discretisation: p0, p1, p2") != std::string::npos);
  CHECK(d.find("more") == std::string::npos);
}

TEST_CASE("solver description: a thousand of them are cut to a count and the first names") {
  auto run = piezosim::testing::run_text(plants(1000));
  const std::string d = run->simulator->solver_description();
  CHECK(d.find("exact discretisation: p0, p1, p2, p3 and 996 more (1000 blocks)") !=
        std::string::npos);
  CHECK(d.size() < 200);
}
