// The rod's modal library against Table 5.1 and the orthonormality conditions (5.15), (5.22).
#include <doctest/doctest.h>

#include <array>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <numbers>

#include "framework/modal/rod.hpp"

namespace {
using piezosim::modal::RodModes;
using piezosim::modal::RodProperties;

// §5.5: ρ = 6000 kg/m³, d = 0.01 m, L = 0.1 m, E = 100 GPa; Table 5.1's B and C.
RodProperties table_5_1_rod(double m, double k) {
  const double area = std::numbers::pi * 0.01 * 0.01 / 4.0;
  RodProperties rod;
  rod.length = 0.1;
  rod.mass_per_length = 6000.0 * area;  // ERRATA 9: 0.4712389 kg/m
  rod.axial_rigidity = 100e9 * area;
  rod.tip_mass = m;
  rod.tip_stiffness = k;
  rod.tip_damping = 0.05;
  rod.distributed_damping = 0.1;
  return rod;
}

double f_khz(const RodModes& modes, int r) {
  return modes.omega(r) / (2.0 * std::numbers::pi) / 1e3;
}

// Composite 20-point Gauss–Legendre over [0, L] in 16 panels: independent of the closed forms.
template <class F>
double integrate(F f, double l) {
  double sum = 0.0;
  const int panels = 16;
  for (int p = 0; p < panels; ++p) {
    const double a = l * p / panels;
    const double b = l * (p + 1) / panels;
    sum += boost::math::quadrature::gauss<double, 20>::integrate(f, a, b);
  }
  return sum;
}
}  // namespace

TEST_CASE("rod modes: Table 5.1, four configurations, first four frequencies within 0.1 %") {
  struct Row {
    double m, k;
    std::array<double, 4> printed_khz;
  };
  // Table 5.1 as printed except C4 f1: the printed 1.39 is truncated, Eq. (5.13) gives 1.3995
  // (ERRATA 10); the table's headers say ω but the values are f = ω/2π.
  const std::array<Row, 4> rows = {{{0.0, 1e10, {20.25, 40.5, 60.76, 81.0}},
                                    {0.0, 0.0, {10.21, 30.62, 51.03, 71.44}},
                                    {0.02, 1e4, {7.31, 24.09, 43.04, 62.79}},
                                    {1.0, 0.0, {1.3995, 20.5, 40.87, 61.27}}}};
  for (const Row& row : rows) {
    const RodModes modes(table_5_1_rod(row.m, row.k), 4);
    for (int r = 0; r < 4; ++r) {
      CAPTURE(row.m);
      CAPTURE(r);
      CHECK(f_khz(modes, r) ==
            doctest::Approx(row.printed_khz[static_cast<std::size_t>(r)]).epsilon(1e-3));
    }
  }
  // The independent reference computation (VALUES.md) to its printed digits.
  const RodModes c4(table_5_1_rod(1.0, 0.0), 1);
  CHECK(f_khz(c4, 0) == doctest::Approx(1.3995).epsilon(5e-5));
}

TEST_CASE("rod modes: closed-form limits, m = 0 and k = 0 is a fixed-free rod, k → ∞ fixed-fixed") {
  const RodProperties free_end = table_5_1_rod(0.0, 0.0);
  const double l = free_end.length;
  const RodModes fixed_free(free_end, 8);
  for (int r = 0; r < 8; ++r)
    CHECK(fixed_free.beta(r) * l == doctest::Approx((r + 0.5) * std::numbers::pi).epsilon(1e-13));
  RodProperties stiff = free_end;
  stiff.tip_stiffness = 1e18;
  const RodModes fixed_fixed(stiff, 8);
  for (int r = 0; r < 8; ++r)
    CHECK(fixed_fixed.beta(r) * l == doctest::Approx((r + 1) * std::numbers::pi).epsilon(1e-8));
  // A huge mass: the first root falls towards 0 and the others towards rπ, none skipped.
  RodProperties heavy = free_end;
  heavy.tip_mass = 1e6;
  const RodModes massive(heavy, 6);
  CHECK(massive.beta(0) * l < 1e-3);
  for (int r = 1; r < 6; ++r) {
    CHECK(massive.beta(r) * l == doctest::Approx(r * std::numbers::pi).epsilon(1e-6));
  }
  // Every root increases strictly and stays in its own interval ((r−1)π, rπ).
  for (int r = 0; r < 6; ++r) {
    CHECK(massive.beta(r) * l > r * std::numbers::pi);
    CHECK(massive.beta(r) * l < (r + 1) * std::numbers::pi);
  }
}

TEST_CASE("rod modes: the k → ∞ and m → ∞ limits far past 1e16 still bracket every root") {
  // Fuzz finding (tests/fuzz/regressions/scenario/rod_huge_tip_stiffness_no_bracket):
  // tip_stiffness = 1e84 made sin(fl(rπ)) ≈ 1e-16 times κ outweigh F(rπ) = rπ(−1)^r, so the
  // bracket ends had one sign and the root finder threw. The roots are rπ to double precision.
  const RodProperties base = table_5_1_rod(0.0, 0.0);
  const double l = base.length;
  for (const double k : {1e30, 1e84, 1e300}) {
    CAPTURE(k);
    RodProperties stiff = base;
    stiff.tip_stiffness = k;
    const RodModes modes(stiff, 8);
    for (int r = 0; r < 8; ++r) {
      CHECK(modes.beta(r) * l == doctest::Approx((r + 1) * std::numbers::pi).epsilon(1e-14));
    }
  }
  for (const double m : {1e30, 1e84}) {
    CAPTURE(m);
    RodProperties heavy = base;
    heavy.tip_mass = m;
    const RodModes modes(heavy, 6);
    CHECK(modes.beta(0) * l < 1e-9);
    for (int r = 1; r < 6; ++r) {
      CHECK(modes.beta(r) * l == doctest::Approx(r * std::numbers::pi).epsilon(1e-14));
    }
  }
}

TEST_CASE("rod modes: mass orthonormality (5.15) and stiffness orthogonality (5.22) to 1e-10") {
  for (const auto& [m, k] : {std::pair{0.02, 1e4}, std::pair{0.0, 1e10}, std::pair{1.0, 0.0}}) {
    const RodProperties rod = table_5_1_rod(m, k);
    const RodModes modes(rod, 6);
    const double l = rod.length;
    for (int r = 0; r < 6; ++r) {
      for (int s = 0; s < 6; ++s) {
        const double mass =
            rod.mass_per_length *
                integrate([&](double x) { return modes.shape(r, x) * modes.shape(s, x); }, l) +
            m * modes.shape(r, l) * modes.shape(s, l);
        const double stiffness =
            rod.axial_rigidity *
                integrate([&](double x) { return modes.slope(r, x) * modes.slope(s, x); }, l) +
            k * modes.shape(r, l) * modes.shape(s, l);
        const double w2 = modes.omega(r) * modes.omega(r);
        CHECK(std::abs(mass - (r == s ? 1.0 : 0.0)) < 1e-10);
        CHECK(std::abs(stiffness - (r == s ? w2 : 0.0)) < 1e-10 * w2);
        // The closed-form overlaps the library uses for d_rs agree with the quadrature.
        CHECK(modes.overlap(r, s) ==
              doctest::Approx(
                  integrate([&](double x) { return modes.shape(r, x) * modes.shape(s, x); }, l))
                  .epsilon(1e-10)
                  .scale(1.0 / rod.mass_per_length));
      }
    }
  }
}

TEST_CASE("rod modes: C3 with 4 modes, φ_r(L), CB = 0, CAB = Σ φ_r(L)² = 43.43881") {
  const RodModes modes(table_5_1_rod(0.02, 1e4), 4);
  const auto model = modes.model();
  const double l = 0.1;
  const std::array<double, 4> tip = {5.067837, -3.298623, 2.132826, -1.525118};
  for (int r = 0; r < 4; ++r) {
    CHECK(modes.shape(r, l) == doctest::Approx(tip[static_cast<std::size_t>(r)]).epsilon(1e-6));
  }
  const Eigen::MatrixXd a = model.state_matrix();
  const Eigen::MatrixXd b = model.input_matrix();
  const Eigen::RowVectorXd c = model.displacement_row();
  CHECK((c * b)(0, 0) == 0.0);
  CHECK((c * a * b)(0, 0) == doctest::Approx(43.43881).epsilon(1e-6));
  // The velocity output is C A (the first k rows of A are [0 I]).
  CHECK((model.velocity_row() - c * a).norm() == 0.0);
  // The full damping matrix (5.25): symmetric, and off-diagonal (C couples the modes).
  const Eigen::MatrixXd& d = model.damping;
  CHECK((d - d.transpose()).norm() <= 1e-14 * d.norm());
  CHECK(d(0, 1) ==
        doctest::Approx(0.1 * modes.overlap(0, 1) + 0.05 * tip[0] * tip[1]).epsilon(1e-6));
  CHECK(std::abs(d(0, 1)) > 0.1 * std::abs(d(0, 0)));
}

TEST_CASE("rod modes: CAB grows with the number of modes kept (ERRATA 12)") {
  const std::array<std::pair<int, double>, 4> cab = {
      {{1, 25.68}, {2, 36.56}, {8, 46.85}, {32, 49.24}}};
  for (const auto& [k, value] : cab) {
    const auto model = RodModes(table_5_1_rod(0.02, 1e4), k).model();
    CHECK((model.displacement_row() * model.state_matrix() * model.input_matrix())(0, 0) ==
          doctest::Approx(value).epsilon(2e-4));
  }
}
