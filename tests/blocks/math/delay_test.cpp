#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.delay: y_k = u_{k−samples}, initial before, no feedthrough") {
  BlockHarness h(
      "math.delay",
      {{"period", 1e-3}, {"offset", 2e-3}, {"samples", std::int64_t{3}}, {"initial", 0.5}}, {2});
  const SampleTime& st = h.block().sample_time();
  CHECK(st.kind == SampleTime::Kind::kDiscrete);
  CHECK(st.period == Rational{1, 1000});
  CHECK(st.offset == Rational{1, 500});
  CHECK_FALSE(h.block().inputs()[0].feedthrough);

  std::vector<V> seen;
  for (int k = 0; k < 6; ++k) {
    h.set_input("u", V{double(k + 1), -double(k + 1)});
    h.hit(2e-3 + k * 1e-3);
    seen.push_back(h.output("y"));
  }
  CHECK(seen[0] == V{0.5, 0.5});
  CHECK(seen[2] == V{0.5, 0.5});
  CHECK(seen[3] == V{1.0, -1.0});
  CHECK(seen[5] == V{3.0, -3.0});

  // output() is pure: evaluating twice without update() gives the same value.
  h.eval(8e-3);
  h.eval(8e-3);
  CHECK(h.output("y") == V{4.0, -4.0});

  h.initialize();  // before the first hit (at the offset) the held output is `initial`
  CHECK(h.output("y") == V{0.5, 0.5});
  h.eval(2e-3);
  CHECK(h.output("y") == V{0.5, 0.5});
}

TEST_CASE("math.delay: period is required and samples must be >= 1") {
  CHECK(parameter_error("math.delay", {}).parameter() == "period");
  CHECK(
      parameter_error("math.delay", {{"period", 1.0}, {"samples", std::int64_t{0}}}).parameter() ==
      "samples");
}

TEST_CASE("math.delay: a delay line of 10^12 samples is refused before it is allocated") {
  const auto e = parameter_error("math.delay",
                                 {{"period", 1e-3}, {"samples", std::int64_t{1'000'000'000'000}}});
  CHECK(e.parameter() == "samples");
  CHECK(e.message().find("1000000000000") != std::string::npos);  // asked for
  CHECK(e.message().find("10000000.0]") != std::string::npos);    // the limit
}
