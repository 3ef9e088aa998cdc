// daq.sample_hold: the DAQ channel between the continuous plant and a discrete controller.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/block.hpp"
#include "framework/random.hpp"

namespace piezosim::blocks {

namespace internal {

// The noise generator is the framework's portable one (framework/random.hpp).
using piezosim::random::NormalGenerator;
using piezosim::random::portable_log;
using piezosim::random::Xoshiro256StarStar;

}  // namespace internal

/// At each hit k (t = offset + k·period) of each channel j:
///   v = u_j(t) + noise_rms·n_k,j     (n: standard normal deviates from `seed`, channels in order)
///   v = clamp(v, lo, hi)              if `range` = [lo, hi] is given
///   v = lo + q·i,  i = min(floor((v − lo)/q + 1/2), 2^bits − 1),  q = (hi − lo)/2^bits
///                                     if bits > 0 (2^bits levels lo, lo + q, …, hi − q; a
///                                     value halfway between two levels goes up; hi reads as
///                                     the top level hi − q, as an ADC's full-scale code)
/// and y at hit k is v of hit k − delay (0 for the first `delay` hits), held until the next
/// hit. u feeds y through only when delay = 0. The noise for a hit is drawn by the previous
/// update() (or initialize()), so output() stays pure. Before the first hit y is 0.
class SampleHold final : public Block {
 public:
  static BlockDescription description();
  explicit SampleHold(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  /// The converted value of channel j for the present input and pending noise.
  double convert(int j) const;
  void draw_noise();

  double noise_rms_;
  std::uint64_t seed_;
  std::size_t delay_;
  bool saturate_ = false;
  double lo_ = 0.0;
  double hi_ = 0.0;
  bool quantise_ = false;
  double step_ = 0.0;       // q, units of u
  double top_level_ = 0.0;  // 2^bits − 1
  internal::NormalGenerator normal_;
  std::vector<double> noise_;  // per channel, for the next hit
  std::vector<double> line_;   // delay_ × width converted samples; slot head_ is the oldest
  std::size_t head_ = 0;
};

}  // namespace piezosim::blocks
