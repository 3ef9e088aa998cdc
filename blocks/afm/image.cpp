// afm.image: the AFM image — samples of height binned into pixels over the scanned area.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/image_sink.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Each sample (x, y, z) falls into pixel (i, j) = (⌊(x − x_lo)/Δx⌋, ⌊(y − y_lo)/Δy⌋),
/// Δx = (x_hi − x_lo)/nx, Δy = (y_hi − y_lo)/ny (x = x_hi and y = y_hi into the last pixel;
/// samples outside the ranges are not counted). The image is the mean z of each pixel's
/// samples, NaN where none fell; row j is at y_j = y_lo + (j + ½)Δy, column i at
/// x_i = x_lo + (i + ½)Δx. Samples are taken at the hits of `period` when it is given,
/// otherwise at every major time of the run (the engine's commit() calls), a repeated call at
/// one instant replacing that instant's sample. Reported at the end of the run (and of one that
/// stopped early) as /images/<block>/{image, count, x, y} with plot = "afm_image": report()
/// hands the image to its sink when that is an ImageSink (framework/image_sink.hpp, as the
/// engine's is), and to nothing else.
class AfmImage final : public Block {
 public:
  static BlockDescription description();
  explicit AfmImage(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override { (void)ctx; }
  void update(const Context& ctx) override;
  void commit(const Context& ctx) override;
  void report(MetricSink& sink) const override;

 private:
  /// The pixel of (x, y) as an index into sum_ and count_, or −1 outside the ranges.
  std::int64_t pixel(double x, double y) const;
  void add(std::int64_t p, double z);

  std::int64_t nx_;
  std::int64_t ny_;
  double x_lo_;
  double y_lo_;
  double dx_;
  double dy_;
  bool discrete_;
  std::vector<double> sum_;
  std::vector<std::int64_t> count_;
  bool has_pending_ = false;  // the latest instant's sample (commit mode), still replaceable
  double pending_t_ = 0.0;
  std::int64_t pending_pixel_ = -1;
  double pending_z_ = 0.0;
};

namespace {
constexpr int kX = 0;
constexpr int kY = 1;
constexpr int kZ = 2;
constexpr double kMaxPixels = 1 << 14;  // per side: a 16384² image is 2 GiB of sums and counts

const NumbersParam kPixels =
    Param::numbers("pixels", "1", "[nx, ny]: pixels along x (columns) and y (rows)")
        .of_length(2)
        .required();
const NumbersParam kXRange =
    Param::numbers("x_range", "m", "[lo, hi]: the imaged span along x").of_length(2).required();
const NumbersParam kYRange =
    Param::numbers("y_range", "m", "[lo, hi]: the imaged span along y").of_length(2).required();
const PeriodParam kPeriod =
    Param::period("period", "sample at these hits (default: every major time step)").positive();

std::int64_t pixel_count(double n, const char* axis) {
  if (!(n >= 1.0 && n <= kMaxPixels && n == std::floor(n))) {
    throw kPixels.error(std::string("the ") + axis + " count must be a whole number in [1, " +
                            std::to_string(static_cast<int>(kMaxPixels)) + "]",
                        "e.g. pixels = [256, 256]");
  }
  return static_cast<std::int64_t>(n);
}

std::vector<double> checked_range(const BlockArgs& args, const NumbersParam& param) {
  std::vector<double> r = param.read(args);
  if (!(r[0] < r[1])) {
    throw ParameterError(param.name, "must be [lo, hi] with lo < hi", "e.g. [0.0, 20e-6]");
  }
  return r;
}
}  // namespace

BlockDescription AfmImage::description() {
  return BlockDescription{"afm.image",
                          "AFM image: the mean height of the samples in each pixel over "
                          "x_range × y_range, written to /images/<block> at the end of the run."}
      .input("x", 1, "m", "fast-axis position the sample is placed at", /*feedthrough=*/false)
      .input("y", 1, "m", "slow-axis position", /*feedthrough=*/false)
      .input("z", 1, "m", "measured height", /*feedthrough=*/false)
      .param(kPixels)
      .param(kXRange)
      .param(kYRange)
      .param(kPeriod);
}

AfmImage::AfmImage(const BlockArgs& args)
    : Block(args),
      nx_(pixel_count(kPixels.read(args)[0], "x")),
      ny_(pixel_count(kPixels.read(args)[1], "y")),
      discrete_(kPeriod.given(args)) {
  const std::vector<double> x = checked_range(args, kXRange);
  const std::vector<double> y = checked_range(args, kYRange);
  x_lo_ = x[0];
  y_lo_ = y[0];
  dx_ = (x[1] - x[0]) / static_cast<double>(nx_);
  dy_ = (y[1] - y[0]) / static_cast<double>(ny_);
  const auto cells = static_cast<std::size_t>(nx_ * ny_);
  sum_.assign(cells, 0.0);
  count_.assign(cells, 0);
  if (discrete_) {
    set_sample_time(SampleTime::discrete(kPeriod.read(args)));
  } else {
    set_sample_time(SampleTime::inherited());
    set_needs_commit();
  }
}

void AfmImage::initialize(double* x0) {
  (void)x0;
  std::fill(sum_.begin(), sum_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0);
  has_pending_ = false;
}

std::int64_t AfmImage::pixel(double x, double y) const {
  const double u = (x - x_lo_) / dx_;
  const double v = (y - y_lo_) / dy_;
  const auto nx = static_cast<double>(nx_);
  const auto ny = static_cast<double>(ny_);
  if (!(u >= 0.0 && u <= nx && v >= 0.0 && v <= ny)) return -1;  // NaN is outside too
  const std::int64_t i = std::min(static_cast<std::int64_t>(u), nx_ - 1);
  const std::int64_t j = std::min(static_cast<std::int64_t>(v), ny_ - 1);
  return j * nx_ + i;
}

void AfmImage::add(std::int64_t p, double z) {
  if (p < 0) return;
  sum_[static_cast<std::size_t>(p)] += z;
  ++count_[static_cast<std::size_t>(p)];
}

void AfmImage::update(const Context& ctx) {
  (void)ctx;
  if (discrete_) add(pixel(in(kX)[0], in(kY)[0]), in(kZ)[0]);
}

void AfmImage::commit(const Context& ctx) {
  if (discrete_) return;
  if (has_pending_ && ctx.t != pending_t_) add(pending_pixel_, pending_z_);
  has_pending_ = true;
  pending_t_ = ctx.t;
  pending_pixel_ = pixel(in(kX)[0], in(kY)[0]);
  pending_z_ = in(kZ)[0];
}

void AfmImage::report(MetricSink& sink) const {
  auto* images = dynamic_cast<ImageSink*>(&sink);
  if (images == nullptr) return;
  ImageValue image;
  image.block = name();
  image.plot = "afm_image";  // on /images/<block>: the block logs no signals of its own
  image.x_unit = inputs()[kX].unit;
  image.y_unit = inputs()[kY].unit;
  image.unit = inputs()[kZ].unit;
  image.x.resize(static_cast<std::size_t>(nx_));
  image.y.resize(static_cast<std::size_t>(ny_));
  for (std::int64_t i = 0; i < nx_; ++i) {
    image.x[static_cast<std::size_t>(i)] = x_lo_ + (static_cast<double>(i) + 0.5) * dx_;
  }
  for (std::int64_t j = 0; j < ny_; ++j) {
    image.y[static_cast<std::size_t>(j)] = y_lo_ + (static_cast<double>(j) + 0.5) * dy_;
  }
  image.count = count_;
  std::vector<double> sum = sum_;
  if (has_pending_ && pending_pixel_ >= 0) {
    sum[static_cast<std::size_t>(pending_pixel_)] += pending_z_;
    ++image.count[static_cast<std::size_t>(pending_pixel_)];
  }
  image.image.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) {
    image.image[k] = image.count[k] > 0 ? sum[k] / static_cast<double>(image.count[k])
                                        : std::numeric_limits<double>::quiet_NaN();
  }
  images->image(image);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::AfmImage);
