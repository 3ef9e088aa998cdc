// rk4: the classical fourth-order Runge–Kutta method with the fixed step settings.max_step,
// for reference runs and real-time-like fixed-step execution.
//
// The last step before t_stop is shortened so that time() lands on t_stop exactly. Zero crossings
// are detected by a sign change of g between the ends of a step and located by the Illinois
// method on the step length: each trial point re-integrates the step from its start with one RK4
// step of the trial length, so the located state has the accuracy of an RK4 step.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "solvers/integrator_factories.hpp"
#include "solvers/sundials_common.hpp"
#include "solvers/zero_crossing.hpp"

namespace piezosim {
namespace {

// A final step up to this much longer than h is taken as one step rather than leaving a sliver
// of rounding size behind.
constexpr double kStepStretch = 1e-9;
// Illinois steps before root location falls back to plain bisection, which cannot stall.
constexpr int kIllinoisIterations = 30;

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(const SolverSettings& settings, OdeProblem& problem, int size, int root_count,
                const std::vector<int>& root_directions)
      : problem_(problem),
        h_(settings.max_step),
        max_steps_(settings.max_internal_steps),
        size_(size),
        root_count_(root_count),
        directions_(root_directions.empty() ? std::vector<int>(root_count, 0) : root_directions),
        x_(size),
        x_new_(size),
        x_mid_(size),
        k1_(size),
        k2_(size),
        k3_(size),
        k4_(size),
        stage_(size),
        g_(root_count),
        g_lo_(root_count),
        g_hi_(root_count),
        g_mid_(root_count),
        root_info_(root_count, 0) {}

  void initialize(double t0, const double* x0) override {
    restart(t0, x0);
    initialized_ = true;
  }

  void reset(double t, const double* x) override {
    restart(t, x);
    initialized_ = true;
    ++resets_;
  }

  AdvanceOutcome advance(double t_stop, bool one_step) override;

  double time() const override { return t_; }
  const double* state() const override { return x_.data(); }
  int size() const override { return size_; }
  void root_info(int* fired) const override {
    std::copy(root_info_.begin(), root_info_.end(), fired);
  }

  SolverStats stats() const override {
    SolverStats s;
    s.steps = steps_;
    s.rhs_evals = rhs_evals_;
    s.root_events = root_events_;
    s.resets = resets_;
    return s;
  }

  std::string description() const override {
    return "RK4 (classical Runge-Kutta, fixed step h=" + sundials::format_number(h_) + " s)";
  }

 private:
  void restart(double t, const double* x) {
    if (x != x_.data()) std::copy(x, x + size_, x_.begin());
    t_ = t;
    std::fill(root_info_.begin(), root_info_.end(), 0);
    if (root_count_ > 0) problem_.roots(t_, x_.data(), g_.data());
  }

  void rhs(double t, const double* x, double* dxdt) {
    problem_.rhs(t, x, dxdt, Partition::kAll);
    ++rhs_evals_;
  }

  /// out = one RK4 step of length h from (t0, x0) whose first stage k1 = f(t0, x0) is given.
  void step(double t0, const double* x0, const double* k1, double h, double* out);

  /// Whether g_i crosses zero from lo to hi in an enabled direction (see zero_crossing).
  bool crosses(int i, double lo, double hi) const {
    return zero_crossing(directions_[i], lo, hi) != 0;
  }

  /// Locates the first crossing inside the step [t_, t_ + h] that ended at x_new_, g_hi_; moves
  /// the integrator onto it.
  void locate_root(double h, double t_end);

  OdeProblem& problem_;
  double h_;
  long max_steps_;
  int size_;
  int root_count_;
  std::vector<int> directions_;
  // Work vectors are allocated once: advance() allocates nothing.
  std::vector<double> x_, x_new_, x_mid_, k1_, k2_, k3_, k4_, stage_;
  std::vector<double> g_, g_lo_, g_hi_, g_mid_;
  std::vector<int> root_info_;
  double t_ = 0.0;
  bool initialized_ = false;
  long steps_ = 0;
  long rhs_evals_ = 0;
  long root_events_ = 0;
  long resets_ = 0;
};

void Rk4Integrator::step(double t0, const double* x0, const double* k1, double h, double* out) {
  const int n = size_;
  const double half = 0.5 * h;
  for (int i = 0; i < n; ++i) stage_[i] = x0[i] + half * k1[i];
  rhs(t0 + half, stage_.data(), k2_.data());
  for (int i = 0; i < n; ++i) stage_[i] = x0[i] + half * k2_[i];
  rhs(t0 + half, stage_.data(), k3_.data());
  for (int i = 0; i < n; ++i) stage_[i] = x0[i] + h * k3_[i];
  rhs(t0 + h, stage_.data(), k4_.data());
  const double sixth = h / 6.0;
  for (int i = 0; i < n; ++i) {
    out[i] = x0[i] + sixth * (k1[i] + 2.0 * (k2_[i] + k3_[i]) + k4_[i]);
  }
}

AdvanceOutcome Rk4Integrator::advance(double t_stop, bool one_step) {
  if (!initialized_) throw Error("Integrator::advance called before initialize");
  if (!(t_stop >= t_)) {
    throw Error("Integrator::advance: t_stop = " + std::to_string(t_stop) +
                " is not after the current time " + std::to_string(t_));
  }
  long taken = 0;
  while (t_ < t_stop) {
    if (taken >= max_steps_) {
      throw SolverError(t_, "rk4 advance", "RK4_TOO_MUCH_WORK",
                        std::to_string(max_steps_) + " steps taken before reaching t = " +
                            std::to_string(t_stop) + " s (max_internal_steps)");
    }
    const double remaining = t_stop - t_;
    const bool last = remaining <= h_ * (1.0 + kStepStretch);
    const double h = last ? remaining : h_;
    const double t_end = last ? t_stop : t_ + h;

    rhs(t_, x_.data(), k1_.data());
    step(t_, x_.data(), k1_.data(), h, x_new_.data());
    for (int i = 0; i < size_; ++i) {
      if (!std::isfinite(x_new_[i])) {
        throw SolverError(t_, "rk4 step", "NONFINITE_STATE",
                          "state entry " + std::to_string(i) + " is " + std::to_string(x_new_[i]) +
                              " after a step of h = " + std::to_string(h) +
                              " s (diverging model or step too large)");
      }
    }
    ++taken;
    ++steps_;

    if (root_count_ > 0) {
      problem_.roots(t_end, x_new_.data(), g_hi_.data());
      bool fired = false;
      for (int i = 0; i < root_count_ && !fired; ++i) fired = crosses(i, g_[i], g_hi_[i]);
      if (fired) {
        locate_root(h, t_end);
        ++root_events_;
        return AdvanceOutcome::kRoot;
      }
      g_.swap(g_hi_);
    }
    x_.swap(x_new_);
    t_ = t_end;
    if (one_step && t_ < t_stop) return AdvanceOutcome::kStep;
  }
  return AdvanceOutcome::kReachedStop;
}

void Rk4Integrator::locate_root(double h, double t_end) {
  const double t0 = t_;
  // The same resolution ARKODE's root finder uses: a few hundred ulps of the time.
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t0) + std::abs(h));
  g_lo_ = g_;  // sizes match: no allocation
  double s_lo = 0.0;
  double s_hi = h;

  // Leading function: the one whose linearly interpolated crossing comes first (-1 when the only
  // crossings are exact zeros at s_hi).
  int lead = -1;
  auto find_leading = [&] {
    double max_fraction = -1.0;
    lead = -1;
    for (int i = 0; i < root_count_; ++i) {
      if (!crosses(i, g_lo_[i], g_hi_[i]) || g_hi_[i] == 0.0) continue;
      const double fraction = std::abs(g_hi_[i] / (g_hi_[i] - g_lo_[i]));
      if (fraction > max_fraction) {
        max_fraction = fraction;
        lead = i;
      }
    }
  };

  find_leading();
  double alpha = 1.0;
  int side = 0, previous_side = -1;
  for (int iteration = 0; lead >= 0 && s_hi - s_lo > tol; ++iteration) {
    // Illinois: shift the weight towards the end that was replaced twice in a row, which keeps
    // the secant from converging from one side only.
    alpha = previous_side == side ? (side == 2 ? 2.0 * alpha : 0.5 * alpha) : 1.0;
    const double width = s_hi - s_lo;
    double s_mid = s_hi - width * g_hi_[lead] / (g_hi_[lead] - alpha * g_lo_[lead]);
    if (iteration >= kIllinoisIterations || !(s_mid > s_lo && s_mid < s_hi)) {
      s_mid = s_lo + 0.5 * width;
    }
    // Keep trial points off the ends, as ARKODE does, so that every iteration shrinks the bracket.
    const double inward = width > 5.0 * tol ? 0.1 * width : 0.5 * tol;
    if (s_mid - s_lo < 0.5 * tol) s_mid = s_lo + inward;
    if (s_hi - s_mid < 0.5 * tol) s_mid = s_hi - inward;

    step(t0, x_.data(), k1_.data(), s_mid, x_mid_.data());
    problem_.roots(t0 + s_mid, x_mid_.data(), g_mid_.data());

    previous_side = side;
    bool change = false;
    bool zero = false;
    for (int i = 0; i < root_count_; ++i) {
      if (!crosses(i, g_lo_[i], g_mid_[i])) continue;
      (g_mid_[i] == 0.0 ? zero : change) = true;
    }
    if (change || zero) {
      s_hi = s_mid;
      g_hi_.swap(g_mid_);
      x_new_.swap(x_mid_);
      side = 1;
      if (!change) break;  // g is exactly zero at s_mid and nothing crosses earlier: the root
    } else {
      s_lo = s_mid;
      g_lo_.swap(g_mid_);
      side = 2;
    }
    find_leading();
  }

  // Report the far end of the final bracket: g has changed sign there, so the function that fired
  // is on its new side and does not fire again at the start of the next step.
  for (int i = 0; i < root_count_; ++i) {
    root_info_[i] = zero_crossing(directions_[i], g_lo_[i], g_hi_[i]);
  }
  t_ = s_hi == h ? t_end : t0 + s_hi;
  x_.swap(x_new_);
  g_.swap(g_hi_);
}

}  // namespace

std::unique_ptr<Integrator> make_rk4_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions) {
  return std::make_unique<Rk4Integrator>(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
