// math.delay: a discrete delay line, y_k = u_{k−samples}.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// At hit k (t = offset + k·period) the output is the input sampled `samples` hits earlier,
/// `initial` before that. The output depends only on stored samples: no feedthrough, so a
/// delay breaks an algebraic loop. initialize() writes `initial` to y, the value held before the
/// first hit.
class Delay final : public Block {
 public:
  static BlockDescription description();
  explicit Delay(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  std::size_t samples_;
  double initial_;
  std::vector<double> line_;  // samples_ × width ring buffer; slot head_ is the oldest
  std::size_t head_ = 0;
};

namespace {
const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
// The delay line holds samples × width values: 10^7 samples (80 MB per entry, 14 min at 20 kHz)
// is far past any experiment, and `samples = 1000000000000` is refused before 8 TB are asked for.
const IntegerParam kSamples = Param::integer("samples", "1", "delay in whole sample periods")
                                  .at_least(1)
                                  .at_most(1e7)
                                  .defaults_to(std::int64_t{1});
const NumberParam kInitial =
    Param::number("initial", "", "output before `samples` hits have passed").defaults_to(0.0);
}  // namespace

BlockDescription Delay::description() {
  return BlockDescription{
      "math.delay", "Discrete delay: y_k = u_{k−samples} at the hits of `period` (initial before)."}
      .input("u", kInferredWidth, "", "input, sampled at the hits (width inferred)",
             /*feedthrough=*/false)
      .output("y", kInferredWidth, "", "the delayed input, held between hits")
      .param(kPeriod)
      .param(kOffset)
      .param(kSamples)
      .param(kInitial);
}

Delay::Delay(const BlockArgs& args)
    : Block(args),
      samples_(static_cast<std::size_t>(kSamples.read(args))),
      initial_(kInitial.read(args)) {
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void Delay::finalize_widths() {
  Block::finalize_widths();
  line_.assign(samples_ * static_cast<std::size_t>(in_width(0)), initial_);
}

void Delay::initialize(double* x0) {
  (void)x0;
  std::fill(line_.begin(), line_.end(), initial_);
  head_ = 0;
  // The held output before the first hit (offset > 0), also after an earlier run.
  if (double* y = out(0)) std::fill_n(y, out_width(0), initial_);
}

void Delay::output(const Context& ctx) const {
  (void)ctx;
  const auto w = static_cast<std::size_t>(out_width(0));
  std::copy_n(line_.begin() + static_cast<std::ptrdiff_t>(head_ * w), w, out(0));
}

void Delay::update(const Context& ctx) {
  (void)ctx;
  const auto w = static_cast<std::size_t>(in_width(0));
  std::copy_n(in(0), w, line_.begin() + static_cast<std::ptrdiff_t>(head_ * w));
  head_ = (head_ + 1) % samples_;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Delay);
