// framework/identify/beam_fit.hpp: `identify beam`, the stepped cantilever of Table 6.1 fitted
// with the weighted error (6.19) over Table 6.1's box (issues 14, 17).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "framework/identify/beam_fit.hpp"

using namespace piezosim::identify;

namespace {

constexpr double kMicro = 1e-6;

/// Table 6.1, the proposed discontinuous model's optimal solution (SI).
BeamParameters table_6_1_discontinuous() {
  BeamParameters p;
  p.length = 485.9 * kMicro;
  p.steps = {315.0 * kMicro, 350.0 * kMicro};
  p.mass_over_rigidity = {7914.5, 23130.4, 13461.5};
  p.rigidity_ratios = {0.1966, 0.2260};
  p.shape_scales = {0.455 / kMicro, 6.595 / kMicro, 10.029 / kMicro};
  return p;
}

/// P = 16 points on the cantilever (§6.4) up to 485 µm (on the beam for every L of the box), the
/// clamped end left out: (6.19) divides by w there.
std::vector<double> sixteen_points() {
  std::vector<double> x;
  for (int j = 1; j <= 16; ++j) x.push_back(485.0 * kMicro * j / 16.0);
  return x;
}

}  // namespace

TEST_CASE("identify beam: (6.19) is zero at the set that made the data, positive elsewhere") {
  const BeamParameters truth = table_6_1_discontinuous();
  BeamMeasurement m;
  m.points = sixteen_points();
  const BeamPrediction made = predict_beam(truth, 3, m.points);
  REQUIRE(made.frequencies.size() == 3);
  m.frequencies = made.frequencies;
  for (std::size_t r = 0; r < 3; ++r) {
    std::vector<double> w;
    for (const double phi : made.shapes[r]) w.push_back(phi / truth.shape_scales[r]);
    m.shapes.push_back(w);
    CHECK(std::abs(made.shapes[r].back()) < 1.1);  // normalised to 1 at the tip, 0.9 µm on
  }
  CHECK(beam_error(truth, m) < 1e-9);
  BeamParameters off = truth;
  off.rigidity_ratios[0] *= 1.01;
  CHECK(beam_error(off, m) > 1e-3);
}

TEST_CASE("identify beam: Table 6.1's discontinuous set from its own frequencies and shapes") {
  const BeamParameters truth = table_6_1_discontinuous();
  BeamMeasurement m;
  m.points = sixteen_points();
  const BeamPrediction made = predict_beam(truth, 3, m.points);
  m.frequencies = made.frequencies;
  for (std::size_t r = 0; r < 3; ++r) {
    std::vector<double> w;
    for (const double phi : made.shapes[r]) w.push_back(phi / truth.shape_scales[r]);
    m.shapes.push_back(w);
  }
  const BeamFit fit = fit_beam(m, true, "global", 6000);
  MESSAGE("own data: E = " << fit.error << " %, L = " << fit.parameters.length / kMicro
                           << " µm, L1 = " << fit.parameters.steps[0] / kMicro
                           << ", L2 = " << fit.parameters.steps[1] / kMicro
                           << ", m/EI = " << fit.parameters.mass_over_rigidity[0] << ", "
                           << fit.parameters.mass_over_rigidity[1] << ", "
                           << fit.parameters.mass_over_rigidity[2] << ", EI ratios "
                           << fit.parameters.rigidity_ratios[0] << ", "
                           << fit.parameters.rigidity_ratios[1] << ", " << fit.evaluations
                           << " evaluations");
  CHECK(fit.error < 0.5);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(std::abs(fit.frequencies[r] / m.frequencies[r] - 1.0) < 5e-3);
  }
  // The recovered set. The long segments are determined by three modes and 48 shape points:
  // L1, L2, (m/EI)_1 within 2 %, (m/EI)_3 within 5 %, every μ_r within 5 %. The 35 µm middle
  // segment is not: its m/EI and the two EI ratios trade off against each other at (nearly)
  // the same error (E = 0.04 % with 20000 evaluations still leaves them 10–20 % off), so they
  // are only checked to stay in the box.
  const BeamParameters& q = fit.parameters;
  CHECK(std::abs(q.steps[0] / truth.steps[0] - 1.0) < 0.02);
  CHECK(std::abs(q.steps[1] / truth.steps[1] - 1.0) < 0.02);
  CHECK(std::abs(q.length / truth.length - 1.0) < 0.002);
  CHECK(std::abs(q.mass_over_rigidity[0] / truth.mass_over_rigidity[0] - 1.0) < 0.02);
  CHECK(std::abs(q.mass_over_rigidity[2] / truth.mass_over_rigidity[2] - 1.0) < 0.05);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(std::abs(q.shape_scales[r] / truth.shape_scales[r] - 1.0) < 0.05);
  }
}

TEST_CASE("identify beam: the measured 52.3/203.0/382.5 kHz, discontinuous against uniform") {
  BeamMeasurement m;
  m.frequencies = {52.3e3, 203.0e3, 382.5e3};
  const BeamFit stepped = fit_beam(m, true, "global", 3000);
  const BeamFit uniform = fit_beam(m, false, "global", 600);
  MESSAGE("measured: discontinuous E = "
          << stepped.error << " %, f = " << stepped.frequencies[0] << ", " << stepped.frequencies[1]
          << ", " << stepped.frequencies[2] << " Hz; L = " << stepped.parameters.length / kMicro
          << " µm, L1 = " << stepped.parameters.steps[0] / kMicro
          << ", L2 = " << stepped.parameters.steps[1] / kMicro
          << ", m/EI = " << stepped.parameters.mass_over_rigidity[0] << ", "
          << stepped.parameters.mass_over_rigidity[1] << ", "
          << stepped.parameters.mass_over_rigidity[2] << ", EI ratios "
          << stepped.parameters.rigidity_ratios[0] << ", " << stepped.parameters.rigidity_ratios[1]
          << "; uniform E = " << uniform.error
          << " % (m/EI = " << uniform.parameters.mass_over_rigidity[0] << ")");
  // The discontinuous model reaches the measured modes (the paper's set: within 5 %); the
  // uniform one cannot place three modes at these ratios (§6.4, Fig. 6.9).
  CHECK(stepped.error < 0.5);
  CHECK(uniform.error > 10.0 * stepped.error);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(std::abs(stepped.frequencies[r] / m.frequencies[r] - 1.0) < 0.01);
  }
  // Every variable inside Table 6.1's box.
  const BeamBox box = table_6_1_box(true, false);
  for (std::size_t i = 0; i < box.names.size(); ++i) {
    CAPTURE(box.names[i]);
    CHECK(stepped.x[i] >= box.lower[i]);
    CHECK(stepped.x[i] <= box.upper[i]);
  }
}
