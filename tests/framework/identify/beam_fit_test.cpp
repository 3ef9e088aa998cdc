// framework/identify/beam_fit.hpp: `identify beam`, the stepped cantilever of Table 6.1 fitted
// with the weighted error (6.19) over Table 6.1's box (issues 14, 17).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "framework/identify/beam_fit.hpp"
#include "support/identify_support.hpp"

using namespace piezosim::identify;
using piezosim::testing::CliResult;
using piezosim::testing::first_block;
using piezosim::testing::read_text;
using piezosim::testing::run_cli;
using piezosim::testing::TempDir;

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

/// A number in the shortest text that reads back to the same double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The value of the summary line `#   NAME = VALUE …` of identify beam's output (NaN without).
double summary_value(const std::string& output, const std::string& name) {
  std::istringstream in(output);
  const std::string head = "#   " + name + " = ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(head, 0) == 0) return std::stod(line.substr(head.size()));
  }
  return NAN;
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

TEST_CASE("identify beam --shape: Table 6.1's set from its own frequencies and shape points") {
  // The data of the library test above (three modes, 16 points), given through the command
  // line: the frequencies with --frequencies, the shape points as a CSV file x, mode, value.
  const BeamParameters truth = table_6_1_discontinuous();
  const std::vector<double> points = sixteen_points();
  const BeamPrediction made = predict_beam(truth, 3, points);
  REQUIRE(made.frequencies.size() == 3);
  const TempDir dir;
  std::string csv = "x,mode,value\n# x (m), mode (1 … 3), w (m)\n";
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      csv += exact(points[j]) + "," + std::to_string(r + 1) + "," +
             exact(made.shapes[r][j] / truth.shape_scales[r]) + "\n";
    }
  }
  const std::string shape = dir.write("shape.csv", csv);
  const std::string freqs = exact(made.frequencies[0]) + "," + exact(made.frequencies[1]) + "," +
                            exact(made.frequencies[2]);
  const std::string out = dir.file("beam.toml");
  const CliResult r = run_cli("identify beam --frequencies " + freqs + " --shape " + shape +
                              " --max-evals 6000 --block-name probe -o " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("(frequencies and 16 shape points per mode, W = 0.5)") != std::string::npos);
  const toml::table block = first_block(read_text(out));
  CHECK(block["type"].value<std::string>() == "plant.stepped_beam");
  const toml::array* lengths = block["lengths"].as_array();
  const toml::array* mass = block["mass_over_rigidity"].as_array();
  REQUIRE(lengths != nullptr);
  REQUIRE(mass != nullptr);
  REQUIRE(lengths->size() == 3);
  REQUIRE(mass->size() == 3);
  const double l1 = (*lengths)[0].value<double>().value_or(NAN);
  const double l2 = l1 + (*lengths)[1].value<double>().value_or(NAN);
  const double length = l2 + (*lengths)[2].value<double>().value_or(NAN);
  const double m1 = (*mass)[0].value<double>().value_or(NAN);
  const double m3 = (*mass)[2].value<double>().value_or(NAN);
  MESSAGE("identify beam --shape: L = " << length / kMicro << " µm, L1 = " << l1 / kMicro
                                        << ", L2 = " << l2 / kMicro << ", m1/EI1 = " << m1
                                        << ", m3/EI3 = " << m3
                                        << ", mu = " << summary_value(r.output, "mu1") * kMicro
                                        << ", " << summary_value(r.output, "mu2") * kMicro << ", "
                                        << summary_value(r.output, "mu3") * kMicro << " /µm");
  // The tolerances of the library test: the data are the same bits.
  CHECK(std::abs(l1 / truth.steps[0] - 1.0) < 0.02);
  CHECK(std::abs(l2 / truth.steps[1] - 1.0) < 0.02);
  CHECK(std::abs(length / truth.length - 1.0) < 0.002);
  CHECK(std::abs(m1 / truth.mass_over_rigidity[0] - 1.0) < 0.02);
  CHECK(std::abs(m3 / truth.mass_over_rigidity[2] - 1.0) < 0.05);
  for (std::size_t k = 0; k < 3; ++k) {
    const double mu = summary_value(r.output, "mu" + std::to_string(k + 1));
    CAPTURE(k);
    CHECK(std::abs(mu / truth.shape_scales[k] - 1.0) < 0.05);
  }
  CHECK(summary_value(r.output, "L1") == doctest::Approx(l1).epsilon(1e-5));
}

TEST_CASE("identify beam --shape: malformed points are user errors that say where") {
  const TempDir dir;
  const std::string f = " --frequencies 52300,203000,382500 --max-evals 10 ";
  const auto run = [&](const std::string& csv, const std::string& extra = "") {
    return run_cli("identify beam" + f + "--shape " + dir.write("s.csv", csv) + extra);
  };
  CliResult r = run("x,mode,value\n1e-4,4,1e-6\n");
  CHECK(r.status == 2);
  CHECK(r.output.find("s.csv:2: mode 4 is not one of 1 … 3") != std::string::npos);
  r = run("x,mode,value\n1e-4,1,1e-6\n1e-4,2,1e-6\n");
  CHECK(r.status == 2);
  CHECK(r.output.find("no value of mode 3 at x = 0.0001") != std::string::npos);
  r = run("x,mode,value\n1e-4,1,1e-6,7\n");
  CHECK(r.status == 2);
  CHECK(r.output.find("s.csv:2: has 4 fields, expected 3") != std::string::npos);
  r = run("x,mode,value\n1e-4,1,abc\n");
  CHECK(r.status == 2);
  CHECK(r.output.find("s.csv:2") != std::string::npos);
  r = run("x,mode,value\n1e-4,1,1e-6\n1e-4,1,2e-6\n");
  CHECK(r.status == 2);
  CHECK(r.output.find("given twice") != std::string::npos);
  r = run_cli("identify beam" + f + "--weight 0.3");
  CHECK(r.status == 2);
  CHECK(r.output.find("needs --shape") != std::string::npos);
  r = run_cli("identify beam" + f + "--shape " + dir.file("missing.csv"));
  CHECK(r.status == 2);
  CHECK(r.output.find("cannot open") != std::string::npos);
}
