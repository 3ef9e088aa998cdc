#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/image_sink.hpp"
#include "support/block_harness.hpp"

namespace {
using piezosim::ImageValue;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;

struct Sink : piezosim::MetricSink, piezosim::ImageSink {
  std::vector<ImageValue> images;
  void metric(const std::string&, const std::string&, double, const std::string&) override {}
  void image(const ImageValue& image) override { images.push_back(image); }
};

ImageValue report(BlockHarness& h) {
  Sink sink;
  h.block().report(sink);
  REQUIRE(sink.images.size() == 1);
  return sink.images[0];
}

void sample(BlockHarness& h, double t, double x, double y, double z) {
  h.set_input("x", x);
  h.set_input("y", y);
  h.set_input("z", z);
  h.hit(t);
}

// 4 × 2 pixels of 1 µm × 2 µm over [0, 4 µm] × [−2 µm, 2 µm].
std::map<std::string, piezosim::ParamValue> grid(bool period) {
  std::map<std::string, piezosim::ParamValue> p{
      {"pixels", V{4, 2}}, {"x_range", V{0.0, 4e-6}}, {"y_range", V{-2e-6, 2e-6}}};
  if (period) p["period"] = 1e-3;
  return p;
}
}  // namespace

TEST_CASE("afm.image: the mean of each pixel's samples, NaN where none fell, centres, units") {
  BlockHarness h("afm.image", grid(true));
  sample(h, 0.000, 0.5e-6, -1e-6, 1.0);
  sample(h, 0.001, 0.9e-6, -0.1e-6, 3.0);  // the same pixel (0, 0)
  sample(h, 0.002, 3.5e-6, 1.5e-6, 5.0);   // pixel (3, 1)
  sample(h, 0.003, 4e-6, 2e-6, 7.0);       // the upper corner: into the last pixel too
  sample(h, 0.004, 4.1e-6, 0.0, 100.0);    // outside: not counted
  sample(h, 0.005, 1e-6, -2.5e-6, 100.0);
  const ImageValue img = report(h);
  CHECK(img.block == "dut");
  CHECK(img.plot == "afm_image");
  REQUIRE(img.x.size() == 4);
  REQUIRE(img.y.size() == 2);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(img.x[i] == doctest::Approx(0.5e-6 + 1e-6 * static_cast<double>(i)).epsilon(1e-12));
  }
  CHECK(img.y[0] == doctest::Approx(-1e-6).epsilon(1e-12));
  CHECK(img.y[1] == doctest::Approx(1e-6).epsilon(1e-12));
  CHECK(img.unit == "m");
  CHECK(img.x_unit == "m");
  REQUIRE(img.image.size() == 8);
  CHECK(img.image[0] == 2.0);  // row 0 (y < 0), column 0
  CHECK(img.count[0] == 2);
  CHECK(img.image[4 + 3] == 6.0);  // row 1, column 3
  CHECK(img.count[4 + 3] == 2);
  int empty = 0;
  for (std::size_t k = 0; k < 8; ++k) {
    if (img.count[k] == 0) {
      CHECK(std::isnan(img.image[k]));
      ++empty;
    }
  }
  CHECK(empty == 6);
  // A new run starts from an empty image.
  h.initialize();
  const ImageValue fresh = report(h);
  for (std::size_t k = 0; k < 8; ++k) CHECK(fresh.count[k] == 0);
}

TEST_CASE("afm.image: without a period every major time counts once, its last call winning") {
  BlockHarness h("afm.image", grid(false));
  CHECK(h.block().needs_commit());
  auto commit = [&](double t, double x, double z) {
    h.set_input("x", x);
    h.set_input("y", 0.5e-6);
    h.set_input("z", z);
    h.block().commit(h.context(t));
  };
  commit(0.0, 0.5e-6, 9.0);
  commit(0.0, 0.5e-6, 1.0);  // the same instant again (after an event): replaces
  commit(0.1, 0.5e-6, 3.0);
  commit(0.2, 2.5e-6, 4.0);  // the pending sample is counted at report()
  const ImageValue img = report(h);
  CHECK(img.image[4] == 2.0);  // row 1, column 0: (1 + 3)/2
  CHECK(img.count[4] == 2);
  CHECK(img.image[6] == 4.0);
  CHECK(img.count[6] == 1);
}

TEST_CASE("afm.image: a sink that keeps only metrics gets nothing from it") {
  struct MetricsOnly : piezosim::MetricSink {
    int calls = 0;
    void metric(const std::string&, const std::string&, double, const std::string&) override {
      ++calls;
    }
  } sink;
  BlockHarness h("afm.image", grid(true));
  sample(h, 0.0, 0.5e-6, -1e-6, 1.0);
  h.block().report(sink);
  CHECK(sink.calls == 0);
}

TEST_CASE("afm.image: pixel counts and ranges are checked") {
  auto p = grid(true);
  p["pixels"] = V{4.5, 2};
  CHECK(parameter_error("afm.image", p).parameter() == "pixels");
  p["pixels"] = V{0, 2};
  CHECK(parameter_error("afm.image", p).parameter() == "pixels");
  p = grid(true);
  p["y_range"] = V{1e-6, -1e-6};
  CHECK(parameter_error("afm.image", p).parameter() == "y_range");
}
