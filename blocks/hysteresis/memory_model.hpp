// The memory machine of the memory-based hysteresis models (dissertation §2.3), shared by
// hysteresis.memory_exponential, hysteresis.memory_polynomial and
// hysteresis.memory_exponential_inverse. Not a block.
//
// It follows the exact definition in docs/hysteresis.md ("The memory machine"), which is the
// reading of §2.3.4 and Fig. 2.17 fixed by the project's reference definition: a memory S of
// turning points (oldest first) that starts with the two threshold points, a current curve C
// with an optional target in S, the last input/output and the sign of the last non-zero input
// increment. One step with input v:
//   1. v == v_prev: a dwell, return x_prev (no turning point);
//   2. m = sign(v − v_prev); a sign change of the increments runs REVERSAL(m);
//   3. WIPE(v, m): reaching (≥) the target wipes it and its partner and continues on the curve
//      that was broken when it was recorded (curve alignment, Eq. (2.16)/(2.22); wiping-out),
//      possibly several targets in one step; a threshold is never wiped;
//   4. x = C(v).
// `memory_units` = N counts turning points only; the memory has N + 2 places (the thresholds
// occupy two, only `open` allocation can free them). When full, `open` drops S[0] (the most
// distant target), `closed` refuses the new turning point and heads for the newest stored
// point of the right kind.
//
// Pure evaluation: evaluate(v) runs the step on an O(1) overlay of the committed memory (the
// step only drops the oldest point, appends one point, truncates, or resets to the thresholds),
// so it neither changes the memory nor allocates; commit(v) applies the overlay.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "framework/parameter.hpp"

namespace piezosim::hysteresis {

/// One stored point of the memory. (No default member initialisers: scratch points in the
/// per-sample overlay are written before they are read, and zeroing them costs time.)
struct TurningPoint {
  double v;        ///< input
  double x;        ///< output
  int kind;        ///< +1: a maximum (an ascending curve heads for it); −1: a minimum
  bool threshold;  ///< one of the two threshold points (range end points)
};

/// A curve of the machine: the mapping M(·; P1→P2) of a family, or the unit-scale curve
/// U(·; P1, r). The coefficients c0, c1 are precomputed by the family.
struct MemoryCurve {
  TurningPoint start{0.0, 0.0, 0, false};  ///< P1 (P2 enters only through the coefficients)
  int direction = 1;                       ///< r: +1 ascending shape, −1 descending shape
  int target = -1;                         ///< index into the memory, −1 = no target
  double c0 = 0.0;  ///< family coefficient (linear: f_r(v1); exponential: a_r)
  double c1 = 0.0;  ///< family coefficient (linear: scale s; exponential: k)
  double c2 = 0.0;  ///< family coefficient (exponential: τ_r)
};

enum class Allocation { kOpen, kClosed };

/// The memory S with the edits one step can make, applied lazily over the committed points.
class MemoryOverlay {
 public:
  explicit MemoryOverlay(const std::vector<TurningPoint>& base)
      : base_(base.data()), n_base_(static_cast<int>(base.size())) {}

  const TurningPoint* base() const { return base_; }
  int size() const { return replaced_ ? n_rep_ : n_base_ + (has_extra_ ? 1 : 0); }
  const TurningPoint& at(int i) const {
    if (replaced_) return rep_[i];
    return i < n_base_ ? base_[off_ + i] : extra_;
  }
  /// Drops S[0] (open allocation; before any append of the same step).
  void pop_front() {
    ++off_;
    --n_base_;
  }
  /// Appends one point (at most once per step: one reversal).
  void push_back(const TurningPoint& p) {
    has_extra_ = true;
    extra_ = p;
  }
  /// Keeps the first n points.
  void truncate(int n) {
    if (replaced_) {
      if (n < n_rep_) n_rep_ = n;
    } else if (n <= n_base_) {
      n_base_ = n;
      has_extra_ = false;
    }
  }
  /// Replaces the whole memory by 1 or 2 points (a threshold was reached).
  void replace(const TurningPoint* p, int n) {
    TurningPoint tmp[2] = {p[0], n > 1 ? p[1] : p[0]};  // p may alias this overlay
    rep_[0] = tmp[0];
    rep_[1] = tmp[1];
    n_rep_ = n;
    replaced_ = true;
  }
  /// Writes the edited memory into `points` (the vector the overlay was made from).
  void apply(std::vector<TurningPoint>& points) const {
    if (replaced_) {
      points.assign(rep_, rep_ + n_rep_);
      return;
    }
    if (off_ > 0) points.erase(points.begin(), points.begin() + off_);
    points.resize(static_cast<std::size_t>(n_base_));
    if (has_extra_) points.push_back(extra_);
  }

 private:
  const TurningPoint* base_;
  int off_ = 0;
  int n_base_;
  bool has_extra_ = false;
  TurningPoint extra_;
  bool replaced_ = false;
  int n_rep_ = 0;
  TurningPoint rep_[2];
};

/// Everything of the machine except the memory S.
struct MachineState {
  MemoryCurve curve;
  double v_prev = 0.0;
  double x_prev = 0.0;
  int d_last = 0;  ///< sign of the last non-zero input increment (0 at rest)
  /// Turning points stored right after this step's reversal (−1: no reversal recorded). A
  /// turning point can be recorded and wiped within the same step; it still needs a place.
  int recorded = -1;
};

/// A family of curves: the linear mapping of polynomial reference curves, Eq. (2.11)–(2.13),
/// or the exponential mapping, Eq. (2.6)–(2.7). Interface used by MemoryMachine:
///   MemoryCurve map(P1, P2, target) const;   // M(·; P1→P2)
///   MemoryCurve unit(P1, r) const;           // U(·; P1, r)
///   double eval(const MemoryCurve&, double v) const;

/// Polynomial reference curves f_a (ascending) and f_d (descending), coefficients in
/// increasing powers, evaluated by Horner's rule. Linear mapping, Eq. (2.13):
///   M(v; P1→P2) = x1 + (x2 − x1)(f_r(v) − f_r(v1))/(f_r(v2) − f_r(v1)),
///   U(v; P1, r) = x1 + f_r(v) − f_r(v1).
class LinearMappingFamily {
 public:
  LinearMappingFamily() = default;
  LinearMappingFamily(std::vector<double> ascending, std::vector<double> descending)
      : asc_(std::move(ascending)), desc_(std::move(descending)) {}

  double f(int direction, double v) const {
    const std::vector<double>& c = direction > 0 ? asc_ : desc_;
    double s = 0.0;
    for (std::size_t k = c.size(); k-- > 0;) s = s * v + c[k];
    return s;
  }
  /// The linear mapping needs no reference constants.
  void set_reference(const TurningPoint&, const TurningPoint&) {}
  MemoryCurve map(const TurningPoint& p1, const TurningPoint& p2, int target) const {
    MemoryCurve c;
    c.start = p1;
    c.direction = p2.v > p1.v ? 1 : -1;
    c.target = target;
    c.c0 = f(c.direction, p1.v);
    const double span = f(c.direction, p2.v) - c.c0;
    c.c1 = span != 0.0 ? (p2.x - p1.x) / span : 0.0;
    return c;
  }
  MemoryCurve unit(const TurningPoint& p1, int direction) const {
    MemoryCurve c;
    c.start = p1;
    c.direction = direction;
    c.c0 = f(direction, p1.v);
    c.c1 = 1.0;
    return c;
  }
  double eval(const MemoryCurve& c, double v) const {
    return c.start.x + c.c1 * (f(c.direction, v) - c.c0);
  }

 private:
  std::vector<double> asc_, desc_;
};

/// Exponential mapping, Eq. (2.6)–(2.7) (and (2.27)–(2.28) for the inverse model):
///   M(v; P1→P2) = k (1 + a_r e^{−τ_r (v − v1)}) (v − v1) + x1,
///   k = (x2 − x1)/(v2 − v1) · (1 + a_r e^{−τ_r (v2 − v1)})^{−1};
///   U(v; P1, r) uses k_ref,r, the k of the reference curve of direction r.
class ExponentialMappingFamily {
 public:
  ExponentialMappingFamily() = default;
  ExponentialMappingFamily(double a_asc, double tau_asc, double a_desc, double tau_desc)
      : a_asc_(a_asc), tau_asc_(tau_asc), a_desc_(a_desc), tau_desc_(tau_desc) {}

  /// Sets k_ref,r from the threshold points (called by the machine).
  void set_reference(const TurningPoint& lower, const TurningPoint& upper) {
    k_ref_asc_ = map(lower, upper, -1).c1;
    k_ref_desc_ = map(upper, lower, -1).c1;
  }
  MemoryCurve map(const TurningPoint& p1, const TurningPoint& p2, int target) const {
    MemoryCurve c;
    c.start = p1;
    c.direction = p2.v > p1.v ? 1 : -1;
    c.target = target;
    c.c0 = c.direction > 0 ? a_asc_ : a_desc_;
    c.c2 = c.direction > 0 ? tau_asc_ : tau_desc_;
    const double dv = p2.v - p1.v;
    c.c1 = dv != 0.0 ? (p2.x - p1.x) / dv / (1.0 + c.c0 * std::exp(-c.c2 * dv)) : 0.0;
    return c;
  }
  MemoryCurve unit(const TurningPoint& p1, int direction) const {
    MemoryCurve c;
    c.start = p1;
    c.direction = direction;
    c.c0 = direction > 0 ? a_asc_ : a_desc_;
    c.c2 = direction > 0 ? tau_asc_ : tau_desc_;
    c.c1 = direction > 0 ? k_ref_asc_ : k_ref_desc_;
    return c;
  }
  double eval(const MemoryCurve& c, double v) const {
    const double dv = v - c.start.v;
    return c.c1 * (1.0 + c.c0 * std::exp(-c.c2 * dv)) * dv + c.start.x;
  }

 private:
  double a_asc_ = 0.0, tau_asc_ = 0.0, a_desc_ = 0.0, tau_desc_ = 0.0;
  double k_ref_asc_ = 0.0, k_ref_desc_ = 0.0;
};

/// The memory machine over a curve family.
template <class Family>
class MemoryMachine {
 public:
  /// Capacity reserved when `memory_units` is unlimited; a deeper memory grows the buffer
  /// (the only allocation the machine can make, in commit()).
  static constexpr int kUnlimitedReserve = 1024;

  MemoryMachine() = default;
  /// `lower` = (v_min, x_min), `upper` = (v_max, x_max); units = N turning points or nullopt.
  MemoryMachine(Family family, double v_min, double x_min, double v_max, double x_max,
                std::optional<int> units, Allocation allocation)
      : family_(std::move(family)), units_(units), allocation_(allocation) {
    t_min_ = {v_min, x_min, -1, true};
    t_max_ = {v_max, x_max, +1, true};
    family_.set_reference(t_min_, t_max_);
    points_.reserve(static_cast<std::size_t>(units_ ? *units_ + 3 : kUnlimitedReserve));
    reset();
  }

  /// §3.2: S = [T_max, T_min], C = the ascending reference curve toward T_max, at rest at v_min.
  void reset() {
    points_.clear();
    points_.push_back(t_max_);
    points_.push_back(t_min_);
    state_.curve = family_.map(t_min_, t_max_, 0);
    state_.v_prev = t_min_.v;
    state_.x_prev = t_min_.x;
    state_.d_last = 0;
    state_.recorded = -1;
    peak_ = 0;
    cached_ = false;
  }

  /// The output for input v from the committed memory; changes nothing observable.
  double evaluate(double v) const {
    if (cached_ && cached_v_ == v && cached_base_ == points_.data()) return cached_x_;
    cached_ = true;
    cached_v_ = v;
    cached_base_ = points_.data();
    // Fast path (most samples): a dwell, or a move on in the same direction that does not
    // reach the current target — only v_prev, x_prev and d_last change.
    if (v == state_.v_prev) {
      cached_fast_ = true;
      cached_m_ = state_.d_last;
      cached_x_ = state_.x_prev;
      return cached_x_;
    }
    const int m = v > state_.v_prev ? 1 : -1;
    const int j = state_.curve.target;
    if ((state_.d_last == 0 || m == state_.d_last) &&
        (j < 0 || m * (v - points_[static_cast<std::size_t>(j)].v) < 0)) {
      cached_fast_ = true;
      cached_m_ = m;
      cached_x_ = family_.eval(state_.curve, v);
      return cached_x_;
    }
    cached_fast_ = false;
    // Second fast path: a reversal that is recorded (memory not full) and whose new target,
    // the newest stored point, is not reached in the same step — REVERSAL appends c and
    // heads for S[−2]; WIPE does nothing.
    const auto n = static_cast<int>(points_.size());
    if (state_.d_last != 0 && m != state_.d_last && n >= 1 && !(units_ && n >= *units_ + 2) &&
        m * (v - points_[static_cast<std::size_t>(n - 1)].v) < 0) {
      cached_reversal_ = true;
      const TurningPoint c{state_.v_prev, state_.x_prev, -m, false};
      cached_curve_ = family_.map(c, points_[static_cast<std::size_t>(n - 1)], n - 1);
      cached_m_ = m;
      cached_x_ = family_.eval(cached_curve_, v);
      return cached_x_;
    }
    cached_reversal_ = false;
    // The full step runs on the cache (allocation-free scratch), never on the memory.
    cached_overlay_.emplace(points_);
    cached_state_ = state_;
    step(*cached_overlay_, cached_state_, v);
    cached_x_ = cached_state_.x_prev;
    return cached_x_;
  }

  /// Accepts input v into the memory.
  void commit(double v) {
    evaluate(v);
    if (cached_fast_) {
      state_.v_prev = v;
      state_.x_prev = cached_x_;
      state_.d_last = cached_m_;
    } else if (cached_reversal_) {
      points_.push_back(cached_curve_.start);
      state_.curve = cached_curve_;
      state_.v_prev = v;
      state_.x_prev = cached_x_;
      state_.d_last = cached_m_;
      const auto n = static_cast<int>(points_.size());
      const int recorded =
          n - (points_[0].threshold ? 1 : 0) - (n > 1 && points_[1].threshold ? 1 : 0);
      peak_ = std::max(peak_, recorded);
    } else {
      cached_overlay_->apply(points_);
      state_ = cached_state_;
      peak_ = std::max(peak_, state_.recorded);  // the stored count only grows at reversals
    }
    cached_ = false;
  }

  /// The reference curves: lower(v) = M(v; T_min→T_max), upper(v) = M(v; T_max→T_min).
  double lower(double v) const { return family_.eval(family_.map(t_min_, t_max_, -1), v); }
  double upper(double v) const { return family_.eval(family_.map(t_max_, t_min_, -1), v); }

  const std::vector<TurningPoint>& memory() const { return points_; }
  /// Turning points stored (threshold points not counted).
  int turning_points() const {
    int n = 0;
    for (const auto& p : points_) n += p.threshold ? 0 : 1;
    return n;
  }
  /// The most turning points stored at any moment since reset(), including one recorded and
  /// wiped within the same step: the `memory_units` an unlimited model needed so far.
  int peak_turning_points() const { return peak_; }
  const MachineState& state() const { return state_; }
  const Family& family() const { return family_; }

 private:
  bool full(const MemoryOverlay& s) const { return units_ && s.size() >= *units_ + 2; }

  void step(MemoryOverlay& s, MachineState& st, double v) const {
    st.recorded = -1;
    if (v == st.v_prev) return;  // a dwell records nothing; x_prev is the output
    const int m = v > st.v_prev ? 1 : -1;
    if (st.d_last != 0 && m != st.d_last) reversal(s, st, m);
    st.d_last = m;
    wipe(s, st, v, m);
    st.x_prev = family_.eval(st.curve, v);
    st.v_prev = v;
  }

  // REVERSAL(m): the last sample before the increments changed sign is a turning point.
  void reversal(MemoryOverlay& s, MachineState& st, int m) const {
    const TurningPoint c{st.v_prev, st.x_prev, -m, false};
    if (full(s) && allocation_ == Allocation::kClosed) {
      // Closed and full: c is not recorded; head from c for the newest stored point of kind m.
      int j = s.size() - 1;
      while (j >= 0 && s.at(j).kind != m) --j;
      st.curve = family_.map(c, s.at(j), j);  // thresholds are never removed: j ≥ 0
      return;
    }
    if (full(s)) s.pop_front();  // open and full: drop the most distant (oldest) target
    s.push_back(c);
    const int n = s.size();
    // Threshold points only ever sit at the front (they are oldest and never wiped).
    st.recorded = n - (n > 0 && s.at(0).threshold ? 1 : 0) - (n > 1 && s.at(1).threshold ? 1 : 0);
    st.curve = n >= 2 ? family_.map(s.at(n - 1), s.at(n - 2), n - 2) : family_.unit(c, m);
  }

  // WIPE(v, m): reaching (≥) a target wipes it out; continue on the broken curve.
  void wipe(MemoryOverlay& s, MachineState& st, double v, int m) const {
    while (st.curve.target >= 0) {
      const int j = st.curve.target;
      const TurningPoint t = s.at(j);
      if (m * (v - t.v) < 0) return;  // not reached yet
      if (t.threshold) {
        // A threshold is reached (v = t.v): S = [the other threshold if stored] + [t].
        TurningPoint keep[2];
        int n = 0;
        for (int i = 0; i < s.size(); ++i) {
          if (s.at(i).threshold && s.at(i).kind != t.kind) {
            keep[n++] = s.at(i);
            break;
          }
        }
        keep[n++] = t;
        s.replace(keep, n);
        st.d_last = -m;
        st.curve = n == 2 ? family_.map(keep[1], keep[0], 0) : family_.unit(t, -m);
        return;
      }
      const TurningPoint a = st.curve.start;
      s.truncate(j);  // the target, its partner and any unrecorded transient
      const int n = s.size();
      if (n >= 2) {
        // Curve alignment: continue on the curve broken when t was recorded, Eq. (2.22).
        st.curve = family_.map(s.at(n - 1), s.at(n - 2), n - 2);
        continue;
      }
      // Open only: the broken curve's own target was dropped; keep to the current curve.
      st.curve = family_.map(a, t, -1);
      return;
    }
  }

  Family family_;
  std::optional<int> units_;
  Allocation allocation_ = Allocation::kClosed;
  TurningPoint t_min_, t_max_;
  std::vector<TurningPoint> points_;
  MachineState state_;
  int peak_ = 0;
  // The last evaluation (allocation-free): commit() of the same input applies it.
  mutable bool cached_ = false;
  mutable bool cached_fast_ = false;
  mutable bool cached_reversal_ = false;
  mutable MemoryCurve cached_curve_;
  mutable int cached_m_ = 0;
  mutable double cached_v_ = 0.0;
  mutable double cached_x_ = 0.0;
  mutable const TurningPoint* cached_base_ = nullptr;
  mutable std::optional<MemoryOverlay> cached_overlay_;
  mutable MachineState cached_state_;
};

// ---- Parameters shared by the memory-based blocks (memory_model.cpp). ----

/// `range = [v_min, v_max]` (input range), `output_range`, `memory_units`, `allocation`.
ParamSpec range_param_spec(const std::string& unit, const std::string& doc);
ParamSpec output_range_param_spec(const std::string& unit, const std::string& doc);
ParamSpec memory_units_param_spec();
ParamSpec allocation_param_spec();

/// The values of those parameters; throws ParameterError when a range is empty.
struct MemoryParameters {
  double v_min = 0.0, v_max = 0.0;  ///< input range
  double x_min = 0.0, x_max = 0.0;  ///< output range (when the block has `output_range`)
  std::optional<int> units;         ///< nullopt = unlimited
  Allocation allocation = Allocation::kClosed;
};
MemoryParameters read_memory_parameters(const Parameters& params, bool has_output_range);

/// Throws ParameterError unless the exponential shape (1 + a e^{−τΔ})Δ rises strictly for
/// Δ in [0, width] (direction +1) or [−width, 0] (direction −1): then every curve of that
/// direction between two points is strictly monotone.
void check_exponential_shape(const std::string& a_name, double a, double tau, double width,
                             int direction, const std::string& width_unit);

/// Throws ParameterError unless the polynomial rises strictly over [v_min, v_max] (checked on
/// a grid of 2001 points).
void check_increasing_polynomial(const std::string& name, const std::vector<double>& coeffs,
                                 double v_min, double v_max);

/// "<block>: input u = 120 V is outside range [0, 100]".
std::string outside_range_message(const std::string& block, const std::string& port, double value,
                                  const std::string& unit, double lo, double hi);

}  // namespace piezosim::hysteresis
