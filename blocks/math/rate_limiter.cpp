// math.rate_limiter: y follows u with its slew rate limited to `rising` up and `falling` down.
#include <limits>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// With R = rising, F = falling (units of u per s) and y_prev the output at the previous time
/// it was accepted:
///   y(t) = y_prev + clamp(u(t) − y_prev, −F·Δt, R·Δt)
/// With a `period` T the block is discrete and Δt = T (y_k from y_{k−1} at each hit). Without
/// one it is continuous and is realised as Simulink realises its Rate Limiter: y_prev is the
/// output at the last major time (an instant or an accepted solver step, where commit() stores
/// it) and Δt = t − t_prev, also at the solver's trial stages, so y is continuous in t and
/// never exceeds the limits. This is exact wherever u's slope stays on one side of the limits
/// over a step (a ramp steeper than R gives y = y(t_0) + R·(t − t_0), a step gives
/// min(u, y + R·Δt), a slow input gives y = u); where u's slope crosses a limit inside a step
/// the error is second order in the step. As in Simulink, a jump of u at an instant of the
/// schedule (a step source's switch) is slewed from the last major time before it, at most one
/// step or instant earlier: y(t_0) = y_prev + R·(t_0 − t_prev), not y_prev; a finer log period
/// or max_step bounds that head start. The first output is the input (nothing to limit
/// against before the run).
class RateLimiter final : public Block {
 public:
  static BlockDescription description();
  explicit RateLimiter(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;
  void commit(const Context& ctx) override;

 private:
  double limited(double t) const;
  void accept(double t);

  double rising_;
  double falling_;
  double period_ = 0.0;  // T, s; 0 for the continuous limiter
  double y_prev_ = 0.0;
  double t_prev_ = 0.0;
  bool started_ = false;
};

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const NumberParam kRising =
    Param::number("rising", "/s", "largest rate of increase, units of u per s (default: none)")
        .positive()
        .admits_infinity()
        .defaults_to(kInf);
const NumberParam kFalling =
    Param::number("falling", "/s",
                  "largest rate of decrease, units of u per s, positive (default: none)")
        .positive()
        .admits_infinity()
        .defaults_to(kInf);
const PeriodParam kPeriod =
    Param::period("period", "sample period T of the discrete limiter (default: continuous)")
        .positive();
const PeriodParam kOffset = Param::period("offset", "time of the first hit (discrete only)")
                                .non_negative()
                                .defaults_to(Rational{0, 1});
}  // namespace

BlockDescription RateLimiter::description() {
  return BlockDescription{"math.rate_limiter",
                          "y follows u with its slope limited to [−falling, rising]; discrete "
                          "with a period, continuous without."}
      .input("u", 1, "", "input")
      .output("y", 1, "", "the rate-limited input")
      .param(kRising)
      .param(kFalling)
      .param(kPeriod)
      .param(kOffset);
}

RateLimiter::RateLimiter(const BlockArgs& args)
    : Block(args), rising_(kRising.read(args)), falling_(kFalling.read(args)) {
  if (kPeriod.given(args)) {
    period_ = kPeriod.read(args).to_double();
    set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
  } else {
    // y depends on t between the inputs' changes: continuous, with memory accepted by commit().
    set_sample_time(SampleTime::continuous());
    set_needs_commit();
  }
}

void RateLimiter::initialize(double* x0) {
  (void)x0;
  y_prev_ = 0.0;
  t_prev_ = 0.0;
  started_ = false;
  if (double* y = out(0)) y[0] = 0.0;  // held before a discrete limiter's first hit
}

double RateLimiter::limited(double t) const {
  const double u = in(0)[0];
  if (!started_) return u;
  // Δt ≥ 0: a row read off the solver's interpolant before the last accepted step holds y_prev.
  const double dt = period_ > 0.0 ? period_ : (t > t_prev_ ? t - t_prev_ : 0.0);
  const double up = rising_ == kInf ? kInf : rising_ * dt;  // ∞·0 would be NaN
  const double down = falling_ == kInf ? kInf : falling_ * dt;
  const double change = u - y_prev_;
  return change > up ? y_prev_ + up : (change < -down ? y_prev_ - down : u);
}

void RateLimiter::accept(double t) {
  y_prev_ = limited(t);
  t_prev_ = t;
  started_ = true;
}

void RateLimiter::output(const Context& ctx) const { out(0)[0] = limited(ctx.t); }

// The discrete limiter accepts at its hits, the continuous one at major times.
void RateLimiter::update(const Context& ctx) {
  if (period_ > 0.0) accept(ctx.t);
}

void RateLimiter::commit(const Context& ctx) {
  if (period_ == 0.0) accept(ctx.t);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::RateLimiter);
