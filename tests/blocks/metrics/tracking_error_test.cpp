#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "support/block_harness.hpp"

namespace {
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;

struct Sink : piezosim::MetricSink {
  std::map<std::string, std::pair<double, std::string>> values;
  void metric(const std::string& block, const std::string& name, double value,
              const std::string& unit) override {
    CHECK(block == "dut");
    values[name] = {value, unit};
  }
  double operator[](const std::string& name) const { return values.at(name).first; }
};

// Commits (r_k, y_k) at t_k = 0.1·k, as the engine does at major times.
void feed(BlockHarness& h, const std::vector<double>& r, const std::vector<double>& y) {
  for (std::size_t k = 0; k < r.size(); ++k) {
    h.set_input("r", r[k]);
    h.set_input("y", y[k]);
    h.eval(0.1 * double(k));
    h.block().commit(h.context(0.1 * double(k)));
  }
}
}  // namespace

TEST_CASE("metrics.tracking_error: max |e|, RMS e, percent of r's range, sample count") {
  BlockHarness h("metrics.tracking_error", {{"unit", std::string("V")}});
  CHECK(h.block().needs_commit());
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kInherited);
  // e = 0, 0.5, −0.5, 0, 0.25; r spans [0, 2].
  feed(h, {0.0, 1.0, 2.0, 1.0, 0.5}, {0.0, 0.5, 2.5, 1.0, 0.25});
  CHECK(h.out("e") == 0.25);
  Sink s;
  h.block().report(s);
  CHECK(s["max_abs_error"] == 0.5);
  CHECK(s.values["max_abs_error"].second == "V");
  CHECK(s["rms_error"] == doctest::Approx(std::sqrt((0.25 + 0.25 + 0.0625) / 5)).epsilon(1e-15));
  CHECK(s["max_error_percent"] == doctest::Approx(25.0).epsilon(1e-15));
  CHECK(s.values["max_error_percent"].second == "%");
  CHECK(s["samples"] == 5.0);

  h.initialize();  // a new run starts empty
  Sink empty;
  h.block().report(empty);
  CHECK(empty["samples"] == 0.0);
  CHECK(std::isnan(empty["max_abs_error"]));
}

TEST_CASE("metrics.tracking_error: only samples inside [t_from, t_to] count") {
  BlockHarness h("metrics.tracking_error", {{"t_from", 0.1}, {"t_to", 0.2}});
  feed(h, {0.0, 1.0, 2.0, 1.0, 0.5}, {0.0, 0.5, 2.5, 1.0, 0.25});
  Sink s;
  h.block().report(s);
  CHECK(s["samples"] == 2.0);
  CHECK(s["rms_error"] == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(s["max_error_percent"] == doctest::Approx(50.0).epsilon(1e-15));  // r spans [1, 2]
  CHECK(s.values["rms_error"].second == "m");
}

TEST_CASE("metrics.tracking_error: a second commit at the same instant replaces the first") {
  BlockHarness h("metrics.tracking_error", {});
  h.set_input("r", 1.0);
  h.set_input("y", -4.0);  // before the event at t = 0.3
  h.block().commit(h.context(0.3));
  h.set_input("y", 0.5);  // after it
  h.block().commit(h.context(0.3));
  h.set_input("r", 3.0);
  h.set_input("y", 3.0);
  h.block().commit(h.context(0.4));
  Sink s;
  h.block().report(s);
  CHECK(s["samples"] == 2.0);
  CHECK(s["max_abs_error"] == 0.5);
}

TEST_CASE("metrics.tracking_error: with a period it samples at its hits only") {
  BlockHarness h("metrics.tracking_error", {{"period", 1e-3}});
  CHECK_FALSE(h.block().needs_commit());
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kDiscrete);
  for (int k = 0; k < 4; ++k) {
    h.set_input("r", double(k));
    h.set_input("y", double(k) - (k == 2 ? 1.5 : 0.0));
    h.hit(k * 1e-3);
  }
  Sink s;
  h.block().report(s);
  CHECK(s["samples"] == 4.0);
  CHECK(s["max_abs_error"] == 1.5);
  CHECK(s["max_error_percent"] == doctest::Approx(50.0).epsilon(1e-15));
  CHECK(parameter_error("metrics.tracking_error", {{"t_from", 2.0}, {"t_to", 1.0}}).parameter() ==
        "t_to");
}
