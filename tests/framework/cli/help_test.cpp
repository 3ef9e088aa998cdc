// Every subcommand answers --help and -h with its own usage on stdout and exit status 0, and
// every line it prints ends with a newline.
#include <doctest/doctest.h>

#include <string>

#include "support/cli.hpp"

using piezosim::testing::run_cli;

TEST_CASE("cli: every subcommand answers --help and -h with its own usage, status 0") {
  const char* commands[] = {"run",
                            "validate",
                            "graph",
                            "blocks",
                            "describe",
                            "docs",
                            "sweep",
                            "identify",
                            "identify pi",
                            "identify memory_polynomial",
                            "identify second_order",
                            "identify transfer_function",
                            "modal",
                            "mass-from-shift",
                            "frequency-response"};
  for (const char* command : commands) {
    for (const char* flag : {"--help", "-h"}) {
      CAPTURE(command);
      CAPTURE(flag);
      const auto r = run_cli(std::string(command) + " " + flag);
      CHECK(r.status == 0);
      // Its own usage: the first line names the command (identify's names both models).
      const std::string first = std::string(command).substr(0, std::string(command).find(' '));
      CHECK(r.output.rfind("usage: piezosim " + first, 0) == 0);
      CHECK(!r.output.empty());
      CHECK(r.output.back() == '\n');
    }
  }
}

TEST_CASE("cli: describe solver ends its last line with a newline") {
  const auto r = run_cli("describe solver");
  CHECK(r.status == 0);
  REQUIRE(!r.output.empty());
  CHECK(r.output.back() == '\n');
}
