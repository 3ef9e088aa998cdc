// scenarios/ch5_bandwidth.toml (Fig. 5.11): a controller built on k modes tracks only below
// the plant's mode k + 1. One frequency of the sweep, between modes 2 and 3 (24 kHz, the
// second mode's resonance), with a shorter run.
#include <doctest/doctest.h>

#include <fstream>

#include "support/scenario_support.hpp"

using piezosim::testing::read_text;
using piezosim::testing::run_cli;
using piezosim::testing::source_path;
using piezosim::testing::TempDir;

TEST_CASE("ch5_bandwidth: at the second mode, one mode fails, two and four track") {
  // The scenario without its [sweep] (run one point of it).
  std::string text = read_text(source_path("scenarios/ch5_bandwidth.toml"));
  text = text.substr(0, text.find("[sweep]"));
  TempDir dir;
  const std::string file = dir.write("bw.toml", text);
  const std::string out = dir.file("bw.h5");
  const auto r = run_cli("run " + file + " -q -o " + out +
                         " --set ref.frequency=24e3 --set simulation.t_end=0.8e-3");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto metric = [&](const std::string& block) {
    const auto d = piezosim::testing::read_dataset(out, "/metrics/" + block + "/max_abs_error");
    REQUIRE(d.ok);
    return d.data.at(0);
  };
  const double e1 = metric("err1"), e2 = metric("err2"), e4 = metric("err4");
  MESSAGE("24 kHz, 10 µm: steady error 1 mode " << e1 << " m, 2 modes " << e2 << ", 4 modes "
                                                << e4);
  CHECK(e1 > 10e-6);        // beyond its bandwidth: worse than not moving at all
  CHECK(e2 < 0.1 * 10e-6);  // within 10 %
  CHECK(e4 < 1e-9);         // the full model: exact up to the observer's transient
  CHECK(e1 > 100 * e2);
}
