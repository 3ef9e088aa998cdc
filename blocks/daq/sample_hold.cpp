#include "blocks/daq/sample_hold.hpp"

#include <algorithm>
#include <cmath>

#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
const IntegerParam kBits =
    Param::integer("bits", "1", "resolution: 2^bits levels over `range`; 0 = none")
        .non_negative()
        .at_most(52)
        .defaults_to(std::int64_t{0});
const NumbersParam kRange =
    Param::numbers("range", "", "[lo, hi]: input span; values outside are clipped (±inf: no limit)")
        .of_length(2)
        .admits_minus_infinity()
        .admits_infinity();
const NumberParam kNoiseRms = Param::number("noise_rms", "",
                                            "standard deviation of additive Gaussian noise, "
                                            "added before saturation and quantisation")
                                  .non_negative()
                                  .defaults_to(0.0);
const IntegerParam kSeed =
    Param::integer("seed", "1", "seed of the noise generator").defaults_to(std::int64_t{1});
const IntegerParam kDelay = Param::integer("delay", "1", "transport delay in whole sample periods")
                                .non_negative()
                                .at_most(1e7)  // the delay line: delay × width values
                                .defaults_to(std::int64_t{0});
}  // namespace

BlockDescription SampleHold::description() {
  return BlockDescription{
      "daq.sample_hold",
      "Samples u every `period` with optional noise, saturation, quantisation and delay; "
      "holds between hits."}
      .input("u", kInferredWidth, "", "the continuous signal (width inferred; channels in order)")
      .output("y", kInferredWidth, "", "the converted sample, held between hits")
      .param(kPeriod)
      .param(kOffset)
      .param(kBits)
      .param(kRange)
      .param(kNoiseRms)
      .param(kSeed)
      .param(kDelay);
}

SampleHold::SampleHold(const BlockArgs& args)
    : Block(args),
      noise_rms_(kNoiseRms.read(args)),
      seed_(static_cast<std::uint64_t>(kSeed.read(args))),
      delay_(static_cast<std::size_t>(kDelay.read(args))),
      normal_(seed_) {
  const auto bits = kBits.read(args);
  if (kRange.given(args)) {
    const std::vector<double>& range = kRange.read(args);
    if (range.size() != 2) {
      throw kRange.error("must be [lo, hi], got " + std::to_string(range.size()) + " values");
    }
    lo_ = range[0];
    hi_ = range[1];
    if (!(lo_ < hi_)) {
      throw kRange.error("must be [lo, hi] with lo < hi", "e.g. range = [-10.0, 10.0]");
    }
    saturate_ = true;
  }
  if (bits > 0) {
    if (!saturate_) {
      throw kBits.error("quantisation needs the converter's span `range`",
                        "add range = [lo, hi], or set bits = 0");
    }
    if (!std::isfinite(lo_) || !std::isfinite(hi_)) {
      throw kRange.error("must be finite for quantisation (bits > 0)",
                         "give the converter's span, e.g. range = [-10.0, 10.0], or set bits = 0");
    }
    quantise_ = true;
    const double levels = std::ldexp(1.0, static_cast<int>(bits));
    step_ = (hi_ - lo_) / levels;
    top_level_ = levels - 1.0;
  }
  mutable_inputs()[0].feedthrough = delay_ == 0;
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void SampleHold::finalize_widths() {
  Block::finalize_widths();
  const auto w = static_cast<std::size_t>(in_width(0));
  noise_.assign(w, 0.0);
  line_.assign(delay_ * w, 0.0);
}

void SampleHold::draw_noise() {
  if (noise_rms_ == 0.0) return;  // noise_ stays zero; no deviates are consumed
  for (double& n : noise_) n = noise_rms_ * normal_.next();
}

void SampleHold::initialize(double* x0) {
  (void)x0;
  normal_.reseed(seed_);
  std::fill(noise_.begin(), noise_.end(), 0.0);
  draw_noise();
  std::fill(line_.begin(), line_.end(), 0.0);
  head_ = 0;
  // The held output before the first hit (offset > 0), also after an earlier run.
  if (double* y = out(0)) std::fill_n(y, out_width(0), 0.0);
}

double SampleHold::convert(int j) const {
  double v = in(0)[j] + noise_[static_cast<std::size_t>(j)];
  if (saturate_) v = std::min(std::max(v, lo_), hi_);
  if (quantise_) {
    const double i = std::min(std::floor((v - lo_) / step_ + 0.5), top_level_);
    v = lo_ + step_ * i;
  }
  return v;
}

void SampleHold::output(const Context& ctx) const {
  (void)ctx;
  double* y = out(0);
  const int w = out_width(0);
  if (delay_ == 0) {
    for (int j = 0; j < w; ++j) y[j] = convert(j);
  } else {
    const double* slot = line_.data() + head_ * static_cast<std::size_t>(w);
    if (w == 1) {
      y[0] = slot[0];  // the usual converter: a copy_n of one value would call memmove
    } else {
      std::copy_n(slot, w, y);
    }
  }
}

void SampleHold::update(const Context& ctx) {
  (void)ctx;
  if (delay_ > 0) {
    const int w = in_width(0);
    double* slot = line_.data() + head_ * static_cast<std::size_t>(w);
    for (int j = 0; j < w; ++j) slot[j] = convert(j);
    if (++head_ == delay_) head_ = 0;  // a ring of `delay` slots, without a division per hit
  }
  draw_noise();
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::SampleHold);
