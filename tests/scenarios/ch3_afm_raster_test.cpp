// scenarios/ch3_afm_raster.toml (Fig. 3.16–3.17): the 200 nm grating imaged at line rates of
// 10 to 60 Hz — the scenario's own sweep, 256 lines each — with the robust adaptive controller
// on the fast axis, against PID on it.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;

namespace {

constexpr double kHeight = 200e-9;  // m: the scenario's grating
constexpr double kPitch = 5e-6;

/// The grating of the scenario at x: lines along y, raised on the first half of each pitch.
double grating(double x) {
  const double phase = x / kPitch - std::floor(x / kPitch);
  return phase < 0.5 ? kHeight : 0.0;
}

/// RMS of the image /images/<block> of `file` against the true surface at its pixel centres,
/// over the pixels that hold samples (REQUIREs that nearly all do).
double image_error(const std::string& file, const std::string& block) {
  const Dataset2 image = read_dataset(file, "/images/" + block + "/image");
  const Dataset2 count = read_dataset(file, "/images/" + block + "/count");
  const Dataset2 x = read_dataset(file, "/images/" + block + "/x");
  const Dataset2 y = read_dataset(file, "/images/" + block + "/y");
  REQUIRE(image.ok);
  REQUIRE(count.ok);
  REQUIRE(image.rows == y.data.size());
  REQUIRE(image.cols == x.data.size());
  double sum = 0;
  std::size_t n = 0;
  for (hsize_t j = 0; j < image.rows; ++j) {
    for (hsize_t i = 0; i < image.cols; ++i) {
      const std::size_t k = j * image.cols + i;
      if (count.data[k] == 0) {
        CHECK(std::isnan(image.data[k]));
        continue;
      }
      const double e = image.data[k] - grating(x.data[i]);
      sum += e * e;
      ++n;
    }
  }
  CHECK(static_cast<double>(n) > 0.99 * static_cast<double>(image.data.size()));
  REQUIRE(n > 0);
  return std::sqrt(sum / static_cast<double>(n));
}

double metric(const std::string& file, const std::string& block, const std::string& name) {
  const Dataset2 d = read_dataset(file, "/metrics/" + block + "/" + name);
  INFO(file << ": /metrics/" << block << "/" << name);
  REQUIRE(d.ok);
  return d.data.at(0);
}

}  // namespace

TEST_CASE("scenario ch3_afm_raster: the image error grows with the line rate, more with PID") {
  const TempDir dir;
  const std::string out = dir.file("afm.h5");
  const CliResult r =
      run_cli("sweep " + source_path("scenarios/ch3_afm_raster.toml") + " -q -o " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  const std::vector<int> rates{10, 20, 30, 40, 50, 60};
  std::vector<double> img_ra, img_pid, samples_ra, samples_pid;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const std::string run = dir.file("afm.runs/" + std::to_string(i) + ".h5");
    img_ra.push_back(image_error(run, "img_ra"));
    img_pid.push_back(image_error(run, "img_pid"));
    samples_ra.push_back(metric(run, "err_img_ra", "rms_error"));
    samples_pid.push_back(metric(run, "err_img_pid", "rms_error"));
    MESSAGE(rates[i] << " Hz: image RMS error RA " << img_ra.back() * 1e9 << " nm, PID "
                     << img_pid.back() * 1e9 << " nm; samples RA " << samples_ra.back() * 1e9
                     << " nm, PID " << samples_pid.back() * 1e9 << " nm; fast axis RMS e RA "
                     << metric(run, "err_x_ra", "rms_error") * 1e9 << " nm, PID "
                     << metric(run, "err_x_pid", "rms_error") * 1e9 << " nm");
  }
  for (std::size_t i = 1; i < rates.size(); ++i) {
    // Blurrier with every 10 Hz (Fig. 3.17): the heights against the true surface where the
    // scan places them, with either controller on the fast axis …
    CHECK(samples_ra[i] > samples_ra[i - 1]);
    CHECK(samples_pid[i] > samples_pid[i - 1]);
    CHECK(img_pid[i] > img_pid[i - 1]);
    // … and from 20 Hz on, worse with PID there, in the samples and in the image.
    CHECK(samples_pid[i] > samples_ra[i]);
    CHECK(img_pid[i] > img_ra[i]);
  }
  // The robust adaptive image, too, is far blurrier at 60 Hz than at 10 Hz (between 50 and
  // 60 Hz the pixel grid's beat with the 20 kHz sampling moves it by a few per cent either way).
  CHECK(img_ra.back() > 1.5 * img_ra.front());
  // At 10 Hz both are sharp: within a fifth of the step height per pixel (Fig. 3.16); at 60 Hz
  // PID's image is more than 50 % worse than the robust adaptive one.
  CHECK(img_ra.front() < 0.2 * kHeight);
  CHECK(img_pid.front() < 0.2 * kHeight);
  CHECK(img_pid.back() > 1.5 * img_ra.back());
}
