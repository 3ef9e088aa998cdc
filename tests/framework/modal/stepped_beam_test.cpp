// The stepped-beam modal library (Appendix B, Chapter 6) against closed forms and Table 6.1.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "framework/modal/stepped_beam.hpp"

namespace {
using piezosim::modal::BeamEnd;
using piezosim::modal::SteppedBeamModes;
using piezosim::modal::SteppedBeamProperties;
using Weight = SteppedBeamModes::Weight;

SteppedBeamProperties uniform(int segments, double l = 0.5, double m = 2.0, double ei = 30.0) {
  SteppedBeamProperties b;
  for (int i = 0; i < segments; ++i) {
    b.lengths.push_back(l / segments);
    b.mass_per_length.push_back(m);
    b.flexural_rigidity.push_back(ei);
  }
  return b;
}

double beta_l(const SteppedBeamModes& modes, int r, double l = 0.5, double m = 2.0,
              double ei = 30.0) {
  // ω = (βL)² √(EI/m) / L².
  return std::sqrt(modes.omega(r) * l * l / std::sqrt(ei / m));
}

// Table 6.1's ratio form, EI_1 = 1 N·m² (frequencies depend on the ratios only).
SteppedBeamProperties table_6_1_discontinuous() {
  SteppedBeamProperties b;
  b.lengths = {315.0e-6, 35.0e-6, 135.9e-6};  // L1 = 315.0, L2 = 350.0, L = 485.9 µm
  const std::array<double, 3> q = {7914.5, 23130.4, 13461.5};
  const std::array<double, 3> ei = {1.0, 0.1966, 0.1966 * 0.2260};
  for (std::size_t i = 0; i < 3; ++i) {
    b.flexural_rigidity.push_back(ei[i]);
    b.mass_per_length.push_back(q[i] * ei[i]);
  }
  return b;
}
SteppedBeamProperties table_6_1_uniform() {
  SteppedBeamProperties b;
  b.lengths = {486.7e-6};
  b.flexural_rigidity = {1.0};
  b.mass_per_length = {5294.1};
  return b;
}
double khz(const SteppedBeamModes& m, int r) { return m.omega(r) / (2 * std::numbers::pi) / 1e3; }
}  // namespace

TEST_CASE("stepped beam: a uniform clamped-free beam gives βL = 1.8751, 4.6941, 7.8548, 10.9955") {
  const SteppedBeamModes modes(uniform(1), 6);
  const std::array<double, 4> expected = {1.875104, 4.694091, 7.854757, 10.995541};
  for (int r = 0; r < 4; ++r) {
    CHECK(beta_l(modes, r) == doctest::Approx(expected[static_cast<std::size_t>(r)]).epsilon(1e-6));
  }
  // Higher modes follow cos βL cosh βL = −1: βL → (r − ½)π.
  CHECK(beta_l(modes, 5) == doctest::Approx(5.5 * std::numbers::pi).epsilon(1e-6));
}

TEST_CASE("stepped beam: N equal segments of identical properties are the uniform beam, any N") {
  const SteppedBeamModes one(uniform(1), 8);
  for (int n : {2, 3, 5, 8}) {
    const SteppedBeamModes cut(uniform(n), 8);
    CAPTURE(n);
    for (int r = 0; r < 8; ++r) CHECK(cut.omega(r) == doctest::Approx(one.omega(r)).epsilon(1e-10));
    // The same normalised shapes.
    for (double x : {0.1, 0.26, 0.5}) {
      for (int r = 0; r < 8; ++r) {
        CHECK(cut.shape(r, x) == doctest::Approx(one.shape(r, x)).epsilon(1e-8).scale(1.0));
      }
    }
  }
}

TEST_CASE("stepped beam: other classical ends against their closed forms") {
  struct Case {
    BeamEnd left, right;
    double first_beta_l;
  };
  // pinned-pinned π; clamped-clamped and free-free 4.730041; clamped-pinned 3.926602;
  // clamped-sliding 2.365020 (cos βL sinh βL + sin βL cosh βL = 0).
  const std::array<Case, 5> cases = {{{BeamEnd::kPinned, BeamEnd::kPinned, std::numbers::pi},
                                      {BeamEnd::kClamped, BeamEnd::kClamped, 4.730041},
                                      {BeamEnd::kFree, BeamEnd::kFree, 4.730041},
                                      {BeamEnd::kClamped, BeamEnd::kPinned, 3.926602},
                                      {BeamEnd::kClamped, BeamEnd::kSliding, 2.365020}}};
  for (const Case& c : cases) {
    for (int n : {1, 3}) {
      SteppedBeamProperties b = uniform(n);
      b.left = c.left;
      b.right = c.right;
      const SteppedBeamModes modes(b, 2);
      CAPTURE(piezosim::modal::beam_end_name(c.left));
      CAPTURE(piezosim::modal::beam_end_name(c.right));
      CHECK(beta_l(modes, 0) == doctest::Approx(c.first_beta_l).epsilon(1e-6));
    }
  }
}

TEST_CASE(
    "stepped beam: orthogonality (B.34)/(6.20) and the corrected (B.41) ∫EI φ_r″φ_s″ = ω_r²δ_rs") {
  for (double tip : {0.0, 0.7}) {
    SteppedBeamProperties b = table_6_1_discontinuous();
    b.tip_mass = tip * b.mass_per_length.back() * b.total_length();
    const SteppedBeamModes modes(b, 5);
    const double l = b.total_length();
    for (int r = 0; r < 5; ++r) {
      for (int s = 0; s < 5; ++s) {
        const double mass =
            modes.overlap(r, s, Weight::kMass) + b.tip_mass * modes.shape(r, l) * modes.shape(s, l);
        const double stiffness = modes.overlap(r, s, Weight::kRigidity, 2);
        const double w2 = modes.omega(r) * modes.omega(r);
        CAPTURE(tip);
        CAPTURE(r);
        CAPTURE(s);
        CHECK(std::abs(mass - (r == s ? 1.0 : 0.0)) < 1e-10);
        CHECK(std::abs(stiffness - (r == s ? w2 : 0.0)) < 1e-9 * modes.omega(4) * modes.omega(4));
      }
    }
    // The continuity conditions (B.12)–(B.15) hold at both steps: φ, φ', EIφ'', EIφ'''.
    for (int r = 0; r < 5; ++r) {
      for (int step = 0; step < 2; ++step) {
        const double x = step == 0 ? 315.0e-6 : 350.0e-6;
        const double eps = 1e-14;
        const double ei_left = b.flexural_rigidity[static_cast<std::size_t>(step)];
        const double ei_right = b.flexural_rigidity[static_cast<std::size_t>(step) + 1];
        for (int order = 0; order < 4; ++order) {
          const double left = (order < 2 ? 1.0 : ei_left) * modes.shape(r, x - eps, order);
          const double right = (order < 2 ? 1.0 : ei_right) * modes.shape(r, x + eps, order);
          CAPTURE(order);
          CHECK(left == doctest::Approx(right).epsilon(1e-6));
        }
      }
    }
  }
}

TEST_CASE(
    "stepped beam: a tip mass lowers every frequency, EI φ'''(L) = −m_e ω² φ(L) (ERRATA 20)") {
  const SteppedBeamModes bare(uniform(2), 3);
  SteppedBeamProperties loaded = uniform(2);
  // A tip mass equal to the beam's: first βL = 1.2479 (classical table for M/mL = 1).
  loaded.tip_mass = 2.0 * 0.5;
  const SteppedBeamModes heavy(loaded, 3);
  CHECK(beta_l(heavy, 0) == doctest::Approx(1.24792).epsilon(1e-5));
  for (int r = 0; r < 3; ++r) CHECK(heavy.omega(r) < bare.omega(r));
  // The shear condition at the tip, checked on the shape.
  const double l = 0.5;
  const double w2 = heavy.omega(0) * heavy.omega(0);
  CHECK(30.0 * heavy.shape(0, l, 3) ==
        doctest::Approx(-loaded.tip_mass * w2 * heavy.shape(0, l)).epsilon(1e-7));
}

TEST_CASE("stepped beam: Table 6.1, discontinuous near 52.3/203.0/382.5 kHz, uniform misses") {
  const SteppedBeamModes stepped(table_6_1_discontinuous(), 3);
  const SteppedBeamModes uniform_model(table_6_1_uniform(), 3);
  const std::array<double, 3> measured = {52.3, 203.0, 382.5};
  MESSAGE("Table 6.1 discontinuous: "
          << khz(stepped, 0) << ", " << khz(stepped, 1) << ", " << khz(stepped, 2)
          << " kHz; uniform: " << khz(uniform_model, 0) << ", " << khz(uniform_model, 1) << ", "
          << khz(uniform_model, 2) << " kHz");
  for (int r = 0; r < 3; ++r) {
    const double error = std::abs(khz(stepped, r) / measured[static_cast<std::size_t>(r)] - 1.0);
    CHECK(error < 0.05);  // "within a few per cent" (ERRATA 19)
  }
  // The uniform model: its frequencies stand in the uniform ratios 1 : 6.27 : 17.55, so it
  // cannot match both the first and the third measured mode.
  CHECK(khz(uniform_model, 2) / khz(uniform_model, 0) ==
        doctest::Approx(std::pow(7.854757 / 1.875104, 2)).epsilon(1e-6));
  const double first = std::abs(khz(uniform_model, 0) / measured[0] - 1.0);
  const double third = std::abs(khz(uniform_model, 2) / measured[2] - 1.0);
  CHECK(std::max(first, third) > 0.2);
}
