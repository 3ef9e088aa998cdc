// /images/<block> of a run file (output/hdf5_images.cpp): written through Hdf5Log — by the
// engine from afm.image's report and by hand — and read back with the plain HDF5 C API.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/image_sink.hpp"
#include "output/hdf5_log.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

namespace fs = std::filesystem;
using piezosim::Hdf5Log;
using piezosim::ImageValue;
using piezosim::testing::read_dataset;

namespace {

std::string temp_path(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("piezosim_hdf5_images_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string string_attribute(const std::string& file, const std::string& object,
                             const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t o = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  REQUIRE(o >= 0);
  const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
  REQUIRE(a >= 0);
  const hid_t type = H5Aget_type(a);
  char* text = nullptr;
  std::string value;
  if (H5Tis_variable_str(type) > 0 && H5Aread(a, type, &text) >= 0 && text != nullptr) {
    value = text;
    H5free_memory(text);
  }
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(o);
  H5Fclose(f);
  return value;
}

/// Whether `scale` is attached to dimension `dim` of `dataset`.
bool attached(const std::string& file, const std::string& dataset, const std::string& scale,
              unsigned dim) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t s = H5Dopen2(f, scale.c_str(), H5P_DEFAULT);
  const bool yes = d >= 0 && s >= 0 && H5DSis_attached(d, s, dim) > 0 && H5DSis_scale(s) > 0;
  H5Dclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return yes;
}

ImageValue small_image() {
  // Aggregate initialisation: assigning the short unit strings one by one trips GCC 12's
  // -Wrestrict false positive on std::string::operator=(const char*).
  return ImageValue{"img",
                    "afm_image",
                    {1.0, 2.0, 3.0},
                    {10.0, 20.0},
                    {0.5, std::nan(""), 1.5, 2.5, 3.5, 4.5},
                    {1, 0, 2, 3, 4, 5},
                    "m",
                    "m",
                    "m"};
}

// A raster over a grating imaged at the desired position: a complete little AFM chain.
const char* kScan = R"(
[simulation]
t_end = 0.2
[[block]]
name = "ref"
type = "trajectory.raster"
fast = "triangle"
line_rate = 40.0
x_range = [0.1e-6, 9.9e-6]
y_range = [0.0, 4e-6]
lines = 8
[[block]]
name = "surface"
type = "afm.topography"
pitch = 5e-6
[[block]]
name = "img"
type = "afm.image"
pixels = [20, 8]
x_range = [0.0, 10e-6]
y_range = [0.0, 4e-6]
period = 1e-4
[connections]
surface.x = "ref.x"
surface.y = "ref.y"
img.x = "ref.x"
img.y = "ref.y"
img.z = "surface.z"
[log]
period = 1e-3
signals = ["ref.x"]
)";

}  // namespace

TEST_CASE("Hdf5Log: an image gets /images/<block>/{image, count, x, y} with scales and plot") {
  const std::string path = temp_path("by_hand.h5");
  {
    Hdf5Log log(path, "scenario");
    log.begin();
    log.image(small_image());
    log.close({}, {});
  }
  const auto image = read_dataset(path, "/images/img/image");
  REQUIRE(image.ok);
  CHECK(image.rows == 2);
  CHECK(image.cols == 3);
  CHECK(image.data[0] == 0.5);
  CHECK(std::isnan(image.data[1]));
  CHECK(image.data[5] == 4.5);
  const auto count = read_dataset(path, "/images/img/count");
  REQUIRE(count.ok);
  CHECK(count.data == std::vector<double>{1, 0, 2, 3, 4, 5});
  CHECK(read_dataset(path, "/images/img/x").data == std::vector<double>{1.0, 2.0, 3.0});
  CHECK(read_dataset(path, "/images/img/y").data == std::vector<double>{10.0, 20.0});
  CHECK(string_attribute(path, "/images/img", "plot") == "afm_image");
  CHECK(string_attribute(path, "/images/img/image", "units") == "m");
  for (const char* ds : {"/images/img/image", "/images/img/count"}) {
    CHECK(attached(path, ds, "/images/img/y", 0));
    CHECK(attached(path, ds, "/images/img/x", 1));
  }
}

TEST_CASE("Hdf5Log: no image, no /images, and a malformed image is an Error") {
  const std::string path = temp_path("none.h5");
  {
    Hdf5Log log(path, "scenario");
    log.begin();
    log.close({}, {});
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(H5Lexists(f, "images", H5P_DEFAULT) == 0);
  H5Fclose(f);
  Hdf5Log log(temp_path("bad.h5"), "scenario");
  log.begin();
  ImageValue bad = small_image();
  bad.count.pop_back();
  log.image(bad);
  CHECK_THROWS_AS(log.close({}, {}), piezosim::Error);
}

TEST_CASE("afm.image through the engine: the run file holds the grating's image") {
  const std::string path = temp_path("scan.h5");
  {
    auto sc = piezosim::parse_scenario(kScan, "scan.toml");
    auto diagram = piezosim::Diagram::build(sc);
    piezosim::Simulator sim(*diagram, sc);
    Hdf5Log log(path, sc.text_as_run);
    const auto r = sim.run(&log);
    REQUIRE(r.status == piezosim::RunResult::Status::kCompleted);
    log.close({}, r.metrics);
  }
  const auto image = read_dataset(path, "/images/img/image");
  const auto x = read_dataset(path, "/images/img/x");
  REQUIRE(image.ok);
  REQUIRE(image.rows == 8);
  REQUIRE(image.cols == 20);
  // Sampled where it is (no stage in between), each pixel is the grating's height there: the
  // pixels are 0.5 µm wide and the edges (0, 2.5, 5, 7.5 µm) fall on pixel boundaries.
  for (hsize_t j = 0; j < image.rows; ++j) {
    for (hsize_t i = 0; i < image.cols; ++i) {
      const double xc = x.data[i];
      const double expected = xc - 5e-6 * std::floor(xc / 5e-6) < 2.5e-6 ? 200e-9 : 0.0;
      CHECK(image.data[j * image.cols + i] == doctest::Approx(expected).epsilon(1e-12));
    }
  }
}

TEST_CASE("afm.image through the engine: a run that stops early still writes its image") {
  const std::string path = temp_path("interrupted.h5");
  {
    auto sc = piezosim::parse_scenario(kScan, "scan.toml");
    auto diagram = piezosim::Diagram::build(sc);
    piezosim::Simulator sim(*diagram, sc);
    Hdf5Log log(path, sc.text_as_run);
    const std::atomic<bool> stop{true};
    const auto r = sim.run(&log, &stop);
    CHECK(r.status == piezosim::RunResult::Status::kInterrupted);
    // No close(): the destructor finishes the file (status "incomplete"), images included.
  }
  const auto count = read_dataset(path, "/images/img/count");
  REQUIRE(count.ok);
  double samples = 0;
  for (double c : count.data) samples += c;
  CHECK(samples > 0);
  CHECK(samples < 2000);  // stopped long before the 2001 hits of the whole run
}
