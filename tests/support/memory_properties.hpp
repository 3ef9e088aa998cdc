// The property tests of the memory-based models (issue: "Property tests, each on every
// memory-based block"), written once and run by each block's test file on its own block type.
//
// Expected values come from an independent evaluation of the mapping formulas of the model
// (Eq. (2.6)–(2.7) or Eq. (2.13)) along hand-traced paths, not from the block's machine.
#pragma once

#include <doctest/doctest.h>

#include <functional>
#include <optional>
#include <random>

#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

namespace piezosim::testing::hyst {

/// M(v; (v1, x1) → (v2, x2)) of the model under test, written independently in the test.
using MappingFormula = std::function<double(double v1, double x1, double v2, double x2, double v)>;

struct MemoryModelUnderTest {
  std::string type;
  Values params;              ///< without memory_units / allocation
  std::string in = "u";       ///< input port
  std::string out = "y";      ///< output port
  double lo = 0, hi = 100;    ///< input range
  double x_lo = 0, x_hi = 0;  ///< outputs at the threshold points
  MappingFormula map;
  /// The block's peak number of stored turning points (threshold points not counted).
  std::function<int(BlockHarness& h)> peak_turning_points;
  /// Memory sizes for which closed allocation must stay inside the reference curves. Proved for
  /// the linear mapping with a convex ascending and a concave descending reference; for the
  /// exponential mapping it depends on the shape (see docs/hysteresis.md).
  std::vector<std::int64_t> closed_band_units = {1, 2, 3};

  double at(double fraction) const { return lo + fraction * (hi - lo); }
  double step() const { return (hi - lo) / 400.0; }
  double x_tol() const { return 1e-11 * std::max(1.0, std::abs(x_hi - x_lo)); }
  double lower(double v) const { return map(lo, x_lo, hi, x_hi, v); }
  double upper(double v) const { return map(hi, x_hi, lo, x_lo, v); }

  BlockHarness make(std::optional<std::int64_t> units = std::nullopt,
                    const std::string& allocation = "closed") const {
    Values v = params;
    if (units) v["memory_units"] = *units;
    v["allocation"] = allocation;
    return BlockHarness(type, v);
  }
  std::vector<double> run(BlockHarness& h, const std::vector<double>& inputs) const {
    return drive(h, inputs, in, out);
  }
};

/// Knots (as fractions of the range) of the Fig. 2.9-like input A of the wiping-out tests.
inline const std::vector<double> kKnotsA = {0, 0.8, 0.2, 0.6, 0.3, 0.5, 0.4, 0.55, 0.65, 0.1};
/// The same history without the minor loops that are wiped out by 0.65 (input B).
inline const std::vector<double> kKnotsB = {0, 0.8, 0.2, 0.65, 0.1};

/// Samples of a path through `knots` (fractions), with the segment index of every sample.
struct SampledPath {
  std::vector<double> v;
  std::vector<int> segment;  // 0 for the first sample, k for samples of knots[k−1] → knots[k]
};
inline SampledPath sample(const MemoryModelUnderTest& m, const std::vector<double>& knots,
                          double step) {
  SampledPath p;
  p.v.push_back(m.at(knots[0]));
  p.segment.push_back(0);
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const double a = m.at(knots[k - 1]);
    const double b = m.at(knots[k]);
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / step - 1e-9)));
    for (int i = 1; i <= n; ++i) {
      p.v.push_back(i == n ? b : a + (b - a) * i / n);
      p.segment.push_back(static_cast<int>(k));
    }
  }
  return p;
}

/// The expected output along input A, traced by hand from the rules (targeting, curve
/// alignment onto the broken curve, wiping-out) with the mapping formula only.
inline std::vector<double> expected_path_a(const MemoryModelUnderTest& m, const SampledPath& p) {
  const auto& M = m.map;
  const double v8 = m.at(0.8), v2 = m.at(0.2), v6 = m.at(0.6), v3 = m.at(0.3), v5 = m.at(0.5),
               v4 = m.at(0.4), v65 = m.at(0.65);
  const double x8 = M(m.lo, m.x_lo, m.hi, m.x_hi, v8);  // virgin ascending reference
  const double x2 = M(v8, x8, m.lo, m.x_lo, v2);        // descending toward T_min
  const double x6 = M(v2, x2, v8, x8, v6);
  const double x3 = M(v6, x6, v2, x2, v3);
  const double x5 = M(v3, x3, v6, x6, v5);
  const double x4 = M(v5, x5, v3, x3, v4);
  const double x65 = M(v2, x2, v8, x8, v65);  // after wiping 0.5/0.4 and 0.6/0.3
  std::vector<double> x;
  for (std::size_t k = 0; k < p.v.size(); ++k) {
    const double v = p.v[k];
    switch (p.segment[k]) {
      case 0:
        x.push_back(m.x_lo);
        break;
      case 1:
        x.push_back(M(m.lo, m.x_lo, m.hi, m.x_hi, v));
        break;
      case 2:
        x.push_back(M(v8, x8, m.lo, m.x_lo, v));
        break;
      case 3:
        x.push_back(M(v2, x2, v8, x8, v));
        break;
      case 4:
        x.push_back(M(v6, x6, v2, x2, v));
        break;
      case 5:
        x.push_back(M(v3, x3, v6, x6, v));
        break;
      case 6:
        x.push_back(M(v5, x5, v3, x3, v));
        break;
      case 7:
        x.push_back(v < v5 ? M(v4, x4, v5, x5, v) : M(v3, x3, v6, x6, v));
        break;
      case 8:
        x.push_back(v < v6 ? M(v3, x3, v6, x6, v) : M(v2, x2, v8, x8, v));
        break;
      default:
        x.push_back(v > v2 ? M(v65, x65, v2, x2, v) : M(v8, x8, m.lo, m.x_lo, v));
        break;
    }
  }
  return x;
}

inline std::vector<double> random_input(const MemoryModelUnderTest& m, unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.08, 0.08);
  std::vector<double> v{m.lo};
  double f = 0.0;
  for (int k = 0; k < n; ++k) {
    f = std::clamp(f + d(rng), 0.0, 1.0);
    v.push_back(m.at(f));
  }
  return v;
}

/// A plain transcription of the memory machine's definition (docs/hysteresis.md, "The memory
/// machine"): a growing vector, mutated in place, curves rebuilt from the mapping formula. It
/// shares no code with the blocks; they must agree with it to rounding.
class ReferenceMachine {
 public:
  ReferenceMachine(const MemoryModelUnderTest& m, std::optional<int> units, bool open,
                   MappingFormula unit_curve)
      : m_(m), units_(units), open_(open), unit_(std::move(unit_curve)) {
    s_ = {{m.hi, m.x_hi, +1, true}, {m.lo, m.x_lo, -1, true}};
    curve_ = {s_[1], s_[0], false, 0};
    v_prev_ = m.lo;
    x_prev_ = m.x_lo;
  }
  double step(double v) {
    if (v == v_prev_) return x_prev_;
    const int m = v > v_prev_ ? 1 : -1;
    if (d_last_ != 0 && m != d_last_) reversal(m);
    d_last_ = m;
    wipe(v, m);
    x_prev_ = eval(v);
    v_prev_ = v;
    return x_prev_;
  }

 private:
  struct Pt {
    double v, x;
    int kind;
    bool threshold;
  };
  struct Curve {
    Pt a, b;
    bool unit;  // U(·; a, dir)
    int target;
    int dir = 0;
  };
  double eval(double v) const {
    if (curve_.unit) return unit_(curve_.a.v, curve_.a.x, curve_.dir, 0.0, v);
    return m_.map(curve_.a.v, curve_.a.x, curve_.b.v, curve_.b.x, v);
  }
  void reversal(int m) {
    const Pt c{v_prev_, x_prev_, -m, false};
    const bool full = units_ && static_cast<int>(s_.size()) >= *units_ + 2;
    if (full && !open_) {
      int j = static_cast<int>(s_.size()) - 1;
      while (s_[static_cast<std::size_t>(j)].kind != m) --j;
      curve_ = {c, s_[static_cast<std::size_t>(j)], false, j};
      return;
    }
    if (full) s_.erase(s_.begin());
    s_.push_back(c);
    const auto n = static_cast<int>(s_.size());
    if (n >= 2) {
      curve_ = {s_[static_cast<std::size_t>(n - 1)], s_[static_cast<std::size_t>(n - 2)], false,
                n - 2};
    } else {
      curve_ = {c, c, true, -1, m};
    }
  }
  void wipe(double v, int m) {
    while (curve_.target >= 0) {
      const Pt t = s_[static_cast<std::size_t>(curve_.target)];
      if (m * (v - t.v) < 0) return;
      if (t.threshold) {
        std::vector<Pt> keep;
        for (const Pt& p : s_) {
          if (p.threshold && p.kind != t.kind) keep.push_back(p);
        }
        keep.push_back(t);
        s_ = keep;
        d_last_ = -m;
        if (s_.size() == 2) {
          curve_ = {s_[1], s_[0], false, 0};
        } else {
          curve_ = {t, t, true, -1, -m};
        }
        return;
      }
      const Pt a = curve_.a;
      s_.resize(static_cast<std::size_t>(curve_.target));
      const auto n = static_cast<int>(s_.size());
      if (n >= 2) {
        curve_ = {s_[static_cast<std::size_t>(n - 1)], s_[static_cast<std::size_t>(n - 2)], false,
                  n - 2};
        continue;
      }
      curve_ = {a, t, false, -1};
      return;
    }
  }

  const MemoryModelUnderTest& m_;
  std::optional<int> units_;
  bool open_;
  MappingFormula unit_;  // (v1, x1, dir, unused, v) → U(v; P1, dir)
  std::vector<Pt> s_;
  Curve curve_;
  double v_prev_, x_prev_;
  int d_last_ = 0;
};

/// Compares the block with ReferenceMachine on random inputs, every allocation and size.
inline void check_against_reference(const MemoryModelUnderTest& m, const MappingFormula& unit) {
  for (std::optional<int> units : {std::optional<int>{}, std::optional<int>{1},
                                   std::optional<int>{2}, std::optional<int>{3}}) {
    for (bool open : {false, true}) {
      for (unsigned seed : {31u, 32u, 33u}) {
        ReferenceMachine ref(m, units, open, unit);
        BlockHarness h = units ? m.make(std::int64_t{*units}, open ? "open" : "closed")
                               : m.make(std::nullopt, open ? "open" : "closed");
        const std::vector<double> u = random_input(m, seed, 2000);
        const std::vector<double> x = m.run(h, u);
        double worst = 0.0;
        for (std::size_t k = 0; k < u.size(); ++k) {
          worst = std::max(worst, std::abs(x[k] - ref.step(u[k])));
        }
        CAPTURE(units.value_or(0));
        CAPTURE(open);
        CAPTURE(seed);
        CHECK(worst < 1e-9);
      }
    }
  }
}

/// Runs every property test on model `m` (inside the caller's TEST_CASE, as SUBCASEs).
inline void check_memory_properties(const MemoryModelUnderTest& m) {
  SUBCASE("targeting and curve alignment along a Fig. 2.9-like input (independent formulas)") {
    const SampledPath p = sample(m, kKnotsA, m.step());
    for (const char* alloc : {"closed", "open"}) {
      for (std::optional<std::int64_t> units :
           {std::optional<std::int64_t>{}, std::optional<std::int64_t>{6}}) {
        CAPTURE(alloc);
        BlockHarness h = m.make(units, alloc);
        const std::vector<double> x = m.run(h, p.v);
        const std::vector<double> expected = expected_path_a(m, p);
        CHECK(max_abs_diff(x, expected) < m.x_tol());
      }
    }
  }

  SUBCASE("the output cache: output() twice, at trial inputs, or not at all changes nothing") {
    // The blocks cache the curve of the last output() call (mutable members); the engine may
    // call output() at a solver trial stage with another input, twice at one instant, or not
    // at all before commit(). Every way must give the outputs of the plain one.
    const std::vector<double> u = random_input(m, 11, 600);
    BlockHarness plain = m.make(6);
    const std::vector<double> reference = m.run(plain, u);
    BlockHarness twice = m.make(6), trial = m.make(6), never = m.make(6);
    double worst_twice = 0.0, worst_trial = 0.0, worst_never = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double t = static_cast<double>(k);
      twice.set_input(m.in, u[k]);
      twice.eval(t);
      twice.hit(t);
      worst_twice = std::max(worst_twice, std::abs(twice.out(m.out) - reference[k]));

      // A trial stage sees an input on the far side of the range, then the real one.
      trial.set_input(m.in, u[k] < m.at(0.5) ? m.at(0.95) : m.at(0.05));
      trial.eval(t, /*major=*/false);
      trial.set_input(m.in, u[k]);
      trial.hit(t);
      worst_trial = std::max(worst_trial, std::abs(trial.out(m.out) - reference[k]));

      // Only every 7th instant is evaluated; the others are committed without an output().
      never.set_input(m.in, u[k]);
      if (k % 7 == 0) {
        never.hit(t);
        worst_never = std::max(worst_never, std::abs(never.out(m.out) - reference[k]));
      } else {
        never.block().update(never.context(t));
        never.block().commit(never.context(t));
      }
    }
    CHECK(worst_twice == 0.0);
    CHECK(worst_trial == 0.0);
    CHECK(worst_never == 0.0);
  }

  SUBCASE("targeting: a branch from a turning point reaches the previous one exactly") {
    BlockHarness h = m.make();
    // 0 → 0.8 → 0.2 → 0.8: back at the first turning point.
    const std::vector<double> x = m.run(h, path({m.lo, m.at(0.8), m.at(0.2), m.at(0.8)}, m.step()));
    const double x8 = m.lower(m.at(0.8));
    CHECK(std::abs(x.back() - x8) < m.x_tol());
    // ... and the threshold: 0 → 1 → 0 → 0.5 is back on the virgin curve, memory empty.
    BlockHarness g = m.make();
    const std::vector<double> y = m.run(g, path({m.lo, m.hi, m.lo, m.at(0.5)}, m.step()));
    CHECK(std::abs(y[path({m.lo, m.hi}, m.step()).size() - 1] - m.x_hi) < m.x_tol());
    CHECK(std::abs(y.back() - m.lower(m.at(0.5))) < m.x_tol());
  }

  SUBCASE("wiping-out: after passing a dominant extremum the minor loops are forgotten") {
    for (std::optional<std::int64_t> units :
         {std::optional<std::int64_t>{}, std::optional<std::int64_t>{6}}) {
      BlockHarness a = m.make(units);
      BlockHarness b = m.make(units);
      const SampledPath pa = sample(m, kKnotsA, m.step());
      const SampledPath pb = sample(m, kKnotsB, m.step());
      const std::vector<double> xa = m.run(a, pa.v);
      const std::vector<double> xb = m.run(b, pb.v);
      // Compare the last segments (0.65 → 0.1): same samples in both inputs.
      const std::size_t na = pa.v.size(), nb = pb.v.size();
      const std::size_t tail = path({m.at(0.65), m.at(0.1)}, m.step()).size();
      double worst = 0.0;
      for (std::size_t k = 1; k <= tail; ++k) {
        REQUIRE(pa.v[na - k] == pb.v[nb - k]);
        worst = std::max(worst, std::abs(xa[na - k] - xb[nb - k]));
      }
      CHECK(worst < 1e-12);
    }
  }

  SUBCASE("return-point memory: a closed minor loop returns to its start, then is forgotten") {
    BlockHarness a = m.make();
    BlockHarness b = m.make();
    const std::vector<double> with_loop = {0, 0.8, 0.2, 0.6, 0.35, 0.6, 0.4, 0.7, 0.1};
    const std::vector<double> without = {0, 0.8, 0.2, 0.6, 0.4, 0.7, 0.1};
    std::vector<double> ka, kb;
    for (double f : with_loop) ka.push_back(m.at(f));
    for (double f : without) kb.push_back(m.at(f));
    const std::vector<double> ua = path(ka, m.step()), ub = path(kb, m.step());
    const std::vector<double> xa = m.run(a, ua), xb = m.run(b, ub);
    const std::size_t loop = path({m.at(0.6), m.at(0.35), m.at(0.6)}, m.step()).size() - 1;
    REQUIRE(ua.size() == ub.size() + loop);
    const std::size_t start =
        path(std::vector<double>(ka.begin(), ka.begin() + 4), m.step()).size();
    CHECK(std::abs(xa[start - 1] - xa[start - 1 + loop]) < 1e-12);  // back at the same point
    double worst = 0.0;
    for (std::size_t k = start - 1; k < ub.size(); ++k) {
      worst = std::max(worst, std::abs(xa[k + loop] - xb[k]));
    }
    CHECK(worst < 1e-12);
  }

  SUBCASE("boundedness by the reference curves (unlimited memory, and closed allocation)") {
    std::vector<std::optional<std::int64_t>> sizes = {std::nullopt};
    for (std::int64_t n : m.closed_band_units) sizes.emplace_back(n);
    for (std::optional<std::int64_t> units : sizes) {
      for (unsigned seed : {1u, 2u, 3u, 4u}) {
        BlockHarness h = m.make(units, "closed");
        const std::vector<double> u = random_input(m, seed, 3000);
        const std::vector<double> x = m.run(h, u);
        double excess = 0.0;
        for (std::size_t k = 0; k < u.size(); ++k) {
          const double lo = std::min(m.lower(u[k]), m.upper(u[k]));
          const double hi = std::max(m.lower(u[k]), m.upper(u[k]));
          excess = std::max({excess, lo - x[k], x[k] - hi});
        }
        CAPTURE(units.value_or(0));
        CAPTURE(seed);
        CHECK(excess < m.x_tol());
      }
    }
  }

  SUBCASE("rate independence: the same path at two speeds, and dwells, give the same outputs") {
    std::vector<double> knots;
    for (double f : {0.0, 0.75, 0.25, 0.6, 0.4, 0.9, 0.05, 0.5}) knots.push_back(m.at(f));
    const double coarse = (m.hi - m.lo) / 20.0;
    const std::vector<double> uc = path(knots, coarse);
    const std::vector<double> uf = path(knots, coarse / 8.0);
    std::vector<double> ud;  // the coarse samples, each held for three samples (a dwell)
    for (double u : uc) ud.insert(ud.end(), 3, u);
    BlockHarness hc = m.make(), hf = m.make(), hd = m.make();
    const std::vector<double> xc = m.run(hc, uc), xf = m.run(hf, uf), xd = m.run(hd, ud);
    REQUIRE(uf.size() == 8 * (uc.size() - 1) + 1);
    double worst = 0.0;
    for (std::size_t k = 0; k < uc.size(); ++k) {
      worst = std::max(worst, std::abs(xc[k] - xf[8 * k]));
      worst = std::max(worst, std::abs(xc[k] - xd[3 * k + 2]));
    }
    CHECK(worst < m.x_tol());
  }

  SUBCASE("memory units: N >= D equals the unlimited model; closed needs max(1, D - 1)") {
    for (unsigned seed : {5u, 6u, 7u}) {
      const std::vector<double> u = random_input(m, seed, 400);
      BlockHarness full = m.make();
      const std::vector<double> x_full = m.run(full, u);
      const int depth = m.peak_turning_points(full);
      CAPTURE(depth);
      REQUIRE(depth >= 2);
      BlockHarness open = m.make(depth, "open");
      BlockHarness closed = m.make(depth, "closed");
      BlockHarness lean = m.make(std::max(1, depth - 1), "closed");
      CHECK(max_abs_diff(m.run(open, u), x_full) == 0.0);
      CHECK(max_abs_diff(m.run(closed, u), x_full) == 0.0);
      CHECK(max_abs_diff(m.run(lean, u), x_full) == 0.0);
    }
  }

  SUBCASE("output() is pure: trial evaluations do not change the memory") {
    BlockHarness h = m.make(2, "open");
    BlockHarness ref = m.make(2, "open");
    const std::vector<double> u = random_input(m, 9, 300);
    double worst = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) {
      for (double f : {0.0, 1.0, 0.5, 0.93}) {  // trial stages, including reversals and wipes
        h.set_input(m.in, m.at(f));
        h.eval(static_cast<double>(k), false);
      }
      h.set_input(m.in, u[k]);
      h.eval(static_cast<double>(k), false);
      const double trial = h.out(m.out);
      h.hit(static_cast<double>(k));
      ref.set_input(m.in, u[k]);
      ref.hit(static_cast<double>(k));
      worst = std::max(
          {worst, std::abs(h.out(m.out) - ref.out(m.out)), std::abs(trial - ref.out(m.out))});
    }
    CHECK(worst == 0.0);
  }

  SUBCASE("an input outside the range is a run error, not clamped") {
    BlockHarness h = m.make();
    h.set_input(m.in, m.at(0.5));
    h.hit(0.0);
    h.set_input(m.in, m.hi + 1e-9 * (m.hi - m.lo));
    CHECK_THROWS_AS(h.eval(1.0), piezosim::RunError);
    h.set_input(m.in, m.lo - 1.0);
    CHECK_THROWS_AS(h.eval(1.0), piezosim::RunError);
    h.set_input(m.in, std::nan(""));
    CHECK_THROWS_AS(h.eval(1.0), piezosim::RunError);
    h.set_input(m.in, m.hi);
    CHECK_NOTHROW(h.hit(1.0));
    CHECK(std::abs(h.out(m.out) - m.x_hi) < m.x_tol());
  }
}

}  // namespace piezosim::testing::hyst
