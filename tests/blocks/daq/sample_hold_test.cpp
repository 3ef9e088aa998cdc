#include "blocks/daq/sample_hold.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
namespace internal = piezosim::blocks::internal;

// y at `count` consecutive hits of a 1 ms channel driven by u = `u`.
V run(BlockHarness& h, double u, int count) {
  V ys;
  for (int k = 0; k < count; ++k) {
    h.set_input("u", u);
    h.hit(k * 1e-3);
    ys.push_back(h.out("y"));
  }
  return ys;
}
}  // namespace

TEST_CASE("daq.sample_hold: plain sampling is a discrete feedthrough of u") {
  BlockHarness h("daq.sample_hold", {{"period", 50e-6}, {"offset", std::string("1/40000")}});
  const SampleTime& st = h.block().sample_time();
  CHECK(st.kind == SampleTime::Kind::kDiscrete);
  CHECK(st.period == Rational{1, 20000});
  CHECK(st.offset == Rational{1, 40000});
  CHECK(h.block().inputs()[0].feedthrough);
  h.set_input("u", 0.123456789);
  h.hit(25e-6);
  CHECK(h.out("y") == 0.123456789);
}

TEST_CASE("daq.sample_hold: quantisation to 2^bits mid-tread levels over range, saturation") {
  // range [0, 1], 3 bits: q = 1/8, levels 0, 1/8, …, 7/8.
  BlockHarness h("daq.sample_hold",
                 {{"period", 1e-3}, {"bits", std::int64_t{3}}, {"range", V{0.0, 1.0}}});
  const struct {
    double u, y;
  } cases[] = {
      {0.3, 0.25},      // 2.4 q → level 2
      {0.3125, 0.375},  // exactly 2.5 q: halfway goes up
      {0.062, 0.0},     // just under half a step
      {0.9, 0.875},     // 7.2 q → 7
      {1.0, 0.875},     // full scale reads as the top level
      {1.7, 0.875},     // clipped to hi, then the top level
      {-0.2, 0.0},      // clipped to lo
  };
  for (const auto& c : cases) {
    h.set_input("u", c.u);
    h.hit(0.0);
    CAPTURE(c.u);
    CHECK(h.out("y") == c.y);
  }
  // A symmetric 16-bit span has a level at zero (mid-tread) and q = 20/65536.
  BlockHarness adc("daq.sample_hold",
                   {{"period", 1e-3}, {"bits", std::int64_t{16}}, {"range", V{-10.0, 10.0}}});
  adc.set_input("u", 1e-4);
  adc.hit(0.0);
  CHECK(adc.out("y") == 0.0);
  adc.set_input("u", 1.0);
  adc.hit(1e-3);
  CHECK(adc.out("y") == doctest::Approx(3277 * 20.0 / 65536 - 0.0).epsilon(1e-15));
  // Saturation alone.
  BlockHarness sat("daq.sample_hold", {{"period", 1e-3}, {"range", V{-1.0, 2.0}}});
  sat.set_input("u", 5.0);
  sat.hit(0.0);
  CHECK(sat.out("y") == 2.0);
  sat.set_input("u", 0.3);
  sat.hit(1e-3);
  CHECK(sat.out("y") == 0.3);
}

TEST_CASE("daq.sample_hold: a delay of d samples shows hit k − d, 0 before, no feedthrough") {
  BlockHarness h("daq.sample_hold", {{"period", 1e-3}, {"delay", std::int64_t{2}}});
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  V ys;
  for (int k = 0; k < 5; ++k) {
    h.set_input("u", double(k + 1));
    h.hit(k * 1e-3);
    ys.push_back(h.out("y"));
  }
  CHECK(ys == V{0.0, 0.0, 1.0, 2.0, 3.0});
}

TEST_CASE("daq.sample_hold: noise is reproducible per seed and has the requested RMS") {
  const std::map<std::string, piezosim::ParamValue> p7{
      {"period", 1e-3}, {"noise_rms", 0.5}, {"seed", std::int64_t{7}}};
  BlockHarness a("daq.sample_hold", p7);
  BlockHarness b("daq.sample_hold", p7);
  auto p8 = p7;
  p8["seed"] = std::int64_t{8};
  BlockHarness c("daq.sample_hold", p8);
  const V ya = run(a, 1.0, 200);
  CHECK(ya == run(b, 1.0, 200));  // bit-identical
  const V yc = run(c, 1.0, 200);
  int same = 0;
  for (int k = 0; k < 200; ++k) same += ya[k] == yc[k];
  CHECK(same == 0);
  a.initialize();  // a new run replays the same noise
  CHECK(run(a, 1.0, 200) == ya);

  const int n = 40000;
  const V y = run(c, 0.0, n);
  double sum = 0, sum_sq = 0;
  for (double v : y) {
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n;
  const double rms = std::sqrt(sum_sq / n);
  CHECK(std::abs(mean) < 4 * 0.5 / std::sqrt(double(n)));
  CHECK(rms ==
        doctest::Approx(0.5).epsilon(4 * 0.5 / std::sqrt(2.0 * n) / 0.5));  // ±4σ of the estimate
}

TEST_CASE("daq.sample_hold: the generator's bits are pinned (independent reference)") {
  // xoshiro256** seeded through splitmix64(1); values from a separate Python implementation.
  internal::Xoshiro256StarStar x(1);
  CHECK(x.next() == 0xb3f2af6d0fc710c5ULL);
  CHECK(x.next() == 0x853b559647364ceaULL);
  CHECK(x.next() == 0x92f89756082a4514ULL);
  CHECK(x.next() == 0x642e1c7bc266a3a7ULL);
  internal::NormalGenerator g(1);
  const double expected[] = {1.884396104787977,   0.18978089448693036, 1.302090250702661,
                             -1.9094343319583578, 0.43832091511541,    -0.7923272422638171};
  for (double e : expected) CHECK(g.next() == doctest::Approx(e).epsilon(1e-14));
  // portable_log against the C library's log: the same to within an ulp or two.
  for (double v : {1e-300, 1e-10, 0.001, 0.3, 0.5, 0.7071, 0.99999, 1.0, 1.5, 2.0, 1e10}) {
    CAPTURE(v);
    CHECK(std::abs(internal::portable_log(v) - std::log(v)) <=
          4e-16 * std::max(1.0, std::abs(std::log(v))));
  }
}

TEST_CASE("daq.sample_hold: bits need a range, range needs lo < hi") {
  CHECK(parameter_error("daq.sample_hold", {{"period", 1e-3}, {"bits", std::int64_t{12}}})
            .parameter() == "bits");
  CHECK(
      parameter_error("daq.sample_hold", {{"period", 1e-3}, {"range", V{1.0, 1.0}}}).parameter() ==
      "range");
  CHECK(parameter_error("daq.sample_hold", {{"period", 1e-3}, {"range", V{1.0}}}).parameter() ==
        "range");
  CHECK(parameter_error("daq.sample_hold", {{"period", 1e-3}, {"noise_rms", -1.0}}).parameter() ==
        "noise_rms");
  CHECK(parameter_error("daq.sample_hold", {{"period", 0.0}}).parameter() == "period");
}

TEST_CASE("daq.sample_hold: a delay of 10^9 samples is refused before its line is allocated") {
  const auto e = piezosim::testing::parameter_error(
      "daq.sample_hold", {{"period", 1e-3}, {"delay", std::int64_t{1'000'000'000}}});
  CHECK(e.parameter() == "delay");
  CHECK(e.message().find("1000000000") != std::string::npos);   // asked for
  CHECK(e.message().find("10000000.0]") != std::string::npos);  // the limit
}
