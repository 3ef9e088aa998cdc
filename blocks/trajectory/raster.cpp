// trajectory.raster: the AFM raster scan (§3.4.5): a fast line axis and a slow ramp across lines.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Fast axis x over x_range = [x_lo, x_hi] at f = `line_rate`, one line (trace and retrace) per
/// period 1/f, starting at x_lo at rest:
///   "sine":     x = x_lo + A(1 − cos 2πft), A = (x_hi − x_lo)/2 (the harmonic scan of §3.4.5)
///   "triangle": x rises from x_lo to x_hi in 1/(2f) at slope 2(x_hi − x_lo)f, then falls back
/// Slow axis y: a ramp from y_lo to y_hi over `lines` lines (t_end = lines/f), then held.
/// Both are closed forms of t; the corners (triangle, end of the ramp) are not time events, so
/// that a raster feeding sampled controllers keeps the engine's periodic fast path; a consumer
/// integrated by the solver sees them as kinks its error control resolves.
class RasterTrajectory final : public Block {
 public:
  static BlockDescription description();
  explicit RasterTrajectory(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  bool sine_;
  double rate_;  // line rate f, Hz
  double x_lo_;
  double x_span_;
  double y_lo_;
  double y_span_;
  double t_ramp_;  // lines / f, s
};

namespace {
enum Port : std::uint8_t { kX, kDx, kDdx, kY, kDy, kDdy };

const StringParam kFast = Param::string("fast", "fast-axis waveform: triangle or sine")
                              .one_of({"triangle", "sine"})
                              .defaults_to(std::string("triangle"));
const NumberParam kLineRate =
    Param::number("line_rate", "Hz", "lines per second (one trace and retrace each)")
        .positive()
        .required();
const NumbersParam kXRange =
    Param::numbers("x_range", "m", "[lo, hi]: the fast axis' span").of_length(2).required();
const NumbersParam kYRange =
    Param::numbers("y_range", "m", "[lo, hi]: the slow axis' span").of_length(2).required();
const IntegerParam kLines =
    Param::integer("lines", "1", "scan lines over y_range").positive().at_most(1e9).required();

/// [lo, hi] with lo < hi, else a ParameterError naming `param`.
void check_range(const NumbersParam& param, const std::vector<double>& range) {
  if (!(range[0] < range[1])) {
    throw ParameterError(param.name, "must be [lo, hi] with lo < hi", "e.g. [0.0, 20e-6]");
  }
}
}  // namespace

BlockDescription RasterTrajectory::description() {
  return BlockDescription{"trajectory.raster",
                          "AFM raster scan: fast axis (triangle or sine) at `line_rate` over "
                          "x_range, slow ramp over y_range in `lines` lines, then held."}
      .output("x", 1, "m", "fast-axis position")
      .output("dx", 1, "m/s", "fast-axis velocity")
      .output("ddx", 1, "m/s^2", "fast-axis acceleration")
      .output("y", 1, "m", "slow-axis position")
      .output("dy", 1, "m/s", "slow-axis velocity")
      .output("ddy", 1, "m/s^2", "slow-axis acceleration (zero)")
      .param(kFast)
      .param(kLineRate)
      .param(kXRange)
      .param(kYRange)
      .param(kLines);
}

RasterTrajectory::RasterTrajectory(const BlockArgs& args)
    : Block(args), sine_(kFast.read(args) == "sine"), rate_(kLineRate.read(args)) {
  const std::vector<double>& x = kXRange.read(args);
  const std::vector<double>& y = kYRange.read(args);
  check_range(kXRange, x);
  check_range(kYRange, y);
  x_lo_ = x[0];
  x_span_ = x[1] - x[0];
  y_lo_ = y[0];
  y_span_ = y[1] - y[0];
  t_ramp_ = static_cast<double>(kLines.read(args)) / rate_;
  set_sample_time(SampleTime::continuous());
}

void RasterTrajectory::output(const Context& ctx) const {
  const double t = ctx.t;
  if (sine_) {
    const double w = 2.0 * std::numbers::pi * rate_;
    const double a = 0.5 * x_span_;
    out(kX)[0] = x_lo_ + a * (1.0 - std::cos(w * t));
    out(kDx)[0] = a * w * std::sin(w * t);
    out(kDdx)[0] = a * w * w * std::cos(w * t);
  } else {
    const double cycles = rate_ * t;
    const double phase = cycles - std::floor(cycles);  // in [0, 1): 0 at x_lo, 1/2 at x_hi
    const double slope = 2.0 * x_span_ * rate_;
    const bool rising = phase < 0.5;
    out(kX)[0] = x_lo_ + x_span_ * (rising ? 2.0 * phase : 2.0 - 2.0 * phase);
    out(kDx)[0] = rising ? slope : -slope;
    out(kDdx)[0] = 0.0;
  }
  const bool ramping = t < t_ramp_;
  out(kY)[0] = y_lo_ + y_span_ * (ramping ? t / t_ramp_ : 1.0);
  out(kDy)[0] = ramping ? y_span_ / t_ramp_ : 0.0;
  out(kDdy)[0] = 0.0;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::RasterTrajectory);
