// scenarios/ch5_bandwidth.toml (Fig. 5.11): a controller built on k modes tracks only below
// the plant's mode k + 1. One frequency of the sweep, between modes 2 and 3 (24 kHz, the
// second mode's resonance), with a shorter run.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <complex>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "blocks/observer/observer_design.hpp"
#include "framework/modal/rod.hpp"
#include "support/scenario_support.hpp"

using piezosim::testing::read_text;
using piezosim::testing::run_cli;
using piezosim::testing::source_path;
using piezosim::testing::TempDir;

TEST_CASE("ch5_bandwidth: at the second mode, one mode fails, two and four track") {
  // The scenario without its [sweep] (run one point of it).
  std::string text = read_text(source_path("scenarios/ch5_bandwidth.toml"));
  text = text.substr(0, text.find("[sweep]"));
  TempDir dir;
  const std::string file = dir.write("bw.toml", text);
  const std::string out = dir.file("bw.h5");
  const auto r = run_cli("run " + file + " -q -o " + out +
                         " --set ref.frequency=24e3 --set simulation.t_end=0.8e-3");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto metric = [&](const std::string& block) {
    const auto d = piezosim::testing::read_dataset(out, "/metrics/" + block + "/max_abs_error");
    REQUIRE(d.ok);
    return d.data.at(0);
  };
  const double e1 = metric("err1"), e2 = metric("err2"), e4 = metric("err4");
  MESSAGE("24 kHz, 10 µm: steady error 1 mode " << e1 << " m, 2 modes " << e2 << ", 4 modes "
                                                << e4);
  CHECK(e1 > 10e-6);        // beyond its bandwidth: worse than not moving at all
  CHECK(e2 < 0.1 * 10e-6);  // within 10 %
  CHECK(e4 < 1e-9);         // the full model: exact up to the observer's transient
  CHECK(e1 > 100 * e2);
}

namespace {
/// The C3 rod of scenarios/ch5_bandwidth.toml (Table 5.1, d = 0.01 m, ρ = 6000 kg/m³,
/// E = 100 GPa, m = 0.02 kg, k = 1e4 N/m, C = 0.05 N·s/m, B = 0.1 N·s/m²), `modes` modes.
piezosim::modal::ModalModel bandwidth_rod(int modes) {
  piezosim::modal::RodProperties rod;
  const double area = std::numbers::pi * 0.005 * 0.005;
  rod.length = 0.1;
  rod.mass_per_length = 6000.0 * area;
  rod.axial_rigidity = 1e11 * area;
  rod.tip_mass = 0.02;
  rod.tip_stiffness = 1e4;
  rod.tip_damping = 0.05;
  rod.distributed_damping = 0.1;
  return piezosim::modal::RodModes(rod, modes).model();
}

/// The homogeneous closed loop of one loop of the scenario: the 4-mode plant x, the k-mode
/// observer x̂ (5.36) and the law (5.34) on x̂, u = g(r̈ − K x̂ + …) with
/// K = C_mA_m² + k₁C_mA_m + k₂C_m, g = {C_mA_mB_m}⁻¹:
///   d/dt [x; x̂] = [A, −gBK; LC, A_m − gB_mK − LC_m] [x; x̂].
Eigen::MatrixXd closed_loop(int model_modes, const std::vector<double>& poles) {
  const auto plant = bandwidth_rod(4), model = bandwidth_rod(model_modes);
  const Eigen::MatrixXd a = plant.state_matrix(), b = plant.input_matrix();
  const Eigen::MatrixXd c = plant.displacement_row();
  const Eigen::MatrixXd am = model.state_matrix(), bm = model.input_matrix();
  const Eigen::MatrixXd cm = model.displacement_row();
  std::vector<std::complex<double>> p(poles.begin(), poles.end());
  const Eigen::MatrixXd l = piezosim::blocks::observer_design::place_observer(am, cm, p);
  const double g = 1.0 / (cm * am * bm)(0, 0);
  const Eigen::MatrixXd k = cm * am * am + 7e4 * cm * am + 1.225e9 * cm;
  const auto n = a.rows(), nm = am.rows();
  Eigen::MatrixXd m(n + nm, n + nm);
  m << a, -g * b * k, l * c, am - g * bm * k - l * cm;
  return m;
}

/// The same law on the plant's own first `model_modes` modal states (q₁…q_k, q̇₁…q̇_k), no
/// observer: d/dt x = (A − gBK P) x, P selecting those states of the 4-mode plant.
Eigen::MatrixXd closed_loop_on_plant_states(int model_modes) {
  const auto plant = bandwidth_rod(4), model = bandwidth_rod(model_modes);
  const Eigen::MatrixXd am = model.state_matrix(), bm = model.input_matrix();
  const Eigen::MatrixXd cm = model.displacement_row();
  const double g = 1.0 / (cm * am * bm)(0, 0);
  const Eigen::MatrixXd k = cm * am * am + 7e4 * cm * am + 1.225e9 * cm;
  const int n = plant.modes();
  Eigen::MatrixXd select = Eigen::MatrixXd::Zero(2 * model_modes, 2 * n);
  for (int i = 0; i < model_modes; ++i) {
    select(i, i) = 1;
    select(model_modes + i, n + i) = 1;
  }
  return plant.state_matrix() - g * plant.input_matrix() * k * select;
}

std::complex<double> rightmost_of(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd eig = piezosim::blocks::observer_design::balanced_eigenvalues(m);
  std::complex<double> worst(-1e300, 0);
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (eig(i).real() > worst.real() || (eig(i).real() == worst.real() && eig(i).imag() > 0))
      worst = eig(i);
  }
  return worst;
}
}  // namespace

/// The right-most eigenvalue of the k-mode loop of the scenario (its observer poles as written).
std::complex<double> rightmost(int k) {
  const std::vector<std::vector<double>> poles = {
      {-4.0e4, -5.0e4},
      {-4.0e4, -4.6e4, -5.2e4, -5.8e4},
      {-4.0e4, -4.4e4, -4.8e4, -5.2e4, -5.6e4, -6.0e4},
      {-4.0e4, -4.4e4, -4.8e4, -5.2e4, -5.6e4, -6.0e4, -6.4e4, -6.8e4}};
  return rightmost_of(closed_loop(k, poles[static_cast<std::size_t>(k - 1)]));
}

TEST_CASE(
    "ch5_bandwidth: closed-loop eigenvalues, the 2- and 3-mode loops are unstable by spillover") {
  // (5.34) inverts the model: the loop's internal dynamics are the model's zeros, the rod's
  // anti-resonances (20.4, 40.9, 61.3 kHz), damped at only 0.106 1/s. With the full model the
  // loop's eigenvalues are those zeros, the tracking pair and the observer poles (separation);
  // a truncated model leaves modes out of C, CA, CA² and L (control and observation
  // spillover), which moves them by more than that damping (docs/structures.md §3).
  std::complex<double> w[5];
  for (int k = 1; k <= 4; ++k) {
    w[k] = rightmost(k);
    MESSAGE(k << " modes: right-most closed-loop eigenvalue " << w[k] << " 1/s, "
              << w[k].imag() / (2 * std::numbers::pi) << " Hz");
  }
  CHECK(w[1].real() < 0);
  CHECK(w[4].real() < 0);
  CHECK(w[4].real() == doctest::Approx(-0.106).epsilon(0.01));  // the zeros' own damping
  CHECK(w[2].real() > 0);
  CHECK(w[3].real() > 0);
  CHECK(w[3].real() > 10 * w[2].real());

  // Which spillover: the same law fed the plant's own first k modal states instead of the
  // observer's estimate is stable for every k; the neglected modes keep about their own
  // damping (0.1–0.3 1/s). The observer is what destabilises the 2- and 3-mode loops: the
  // neglected modes enter its innovation through y (observation spillover).
  for (int k = 1; k <= 4; ++k) {
    const auto v = rightmost_of(closed_loop_on_plant_states(k));
    MESSAGE(k << " modes, no observer: right-most closed-loop eigenvalue " << v << " 1/s");
    CHECK(v.real() < 0);
    CHECK(v.real() > -1.0);  // still the lightly damped zeros or neglected modes
    if (k == 4) CHECK(v.real() == doctest::Approx(w[4].real()).epsilon(1e-6));
  }

  // The simulated 3-mode loop grows at that rate: its error envelope over the last two periods
  // of the unstable oscillation against the two before.
  std::string text = read_text(source_path("scenarios/ch5_bandwidth.toml"));
  text = text.substr(0, text.find("[sweep]")) +
         "[log]\nsignals = [\"ref.y\", \"plant3.y\"]\nperiod = 1e-6\n";
  TempDir dir;
  const std::string file = dir.write("bw.toml", text);
  const std::string out = dir.file("bw.h5");
  const auto r = run_cli("run " + file + " -q -o " + out +
                         " --set ref.frequency=24e3 --set simulation.t_end=1.4e-3");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto t = piezosim::testing::read_dataset(out, "/time/log");
  const auto ref = piezosim::testing::read_dataset(out, "/signals/ref/y");
  const auto y = piezosim::testing::read_dataset(out, "/signals/plant3/y");
  REQUIRE((t.ok && ref.ok && y.ok));
  const double period = 2 * std::numbers::pi / w[3].imag(), t_end = t.data.back();
  const auto envelope = [&](double from, double to) {
    double m = 0;
    for (std::size_t i = 0; i < t.data.size(); ++i) {
      if (t.data[i] >= from && t.data[i] < to) m = std::max(m, std::abs(ref.data[i] - y.data[i]));
    }
    return m;
  };
  const double late = envelope(t_end - 2 * period, t_end);
  const double early = envelope(t_end - 4 * period, t_end - 2 * period);
  const double rate = std::log(late / early) / (2 * period);
  MESSAGE("3 modes: simulated growth " << rate << " 1/s, eigenvalue " << w[3].real() << " 1/s");
  CHECK(rate == doctest::Approx(w[3].real()).epsilon(0.01));
}

TEST_CASE("ch5_bandwidth_state: on the plant's own modal states, k modes track up to mode k") {
  // Fig. 5.11's trend without the observer: at the plant's mode r + 1 every controller of r
  // modes or fewer is beyond its bandwidth (worse than not moving: the error exceeds the
  // 10 µm amplitude), while those of r + 1 modes or more track.
  std::string text = read_text(source_path("scenarios/ch5_bandwidth_state.toml"));
  text = text.substr(0, text.find("[sweep]"));
  TempDir dir;
  const std::string file = dir.write("bws.toml", text);
  const auto errors = [&](const std::string& frequency) {
    const std::string out = dir.file("bws_" + frequency + ".h5");
    const auto r = run_cli("run " + file + " -q -o " + out + " --set ref.frequency=" + frequency +
                           " --set simulation.t_end=0.8e-3");
    INFO(r.output);
    REQUIRE(r.status == 0);
    std::vector<double> e;
    for (int k = 1; k <= 4; ++k) {
      const auto d = piezosim::testing::read_dataset(
          out, "/metrics/err" + std::to_string(k) + "/max_abs_error");
      REQUIRE(d.ok);
      e.push_back(d.data.at(0));
    }
    MESSAGE(frequency << " Hz: steady error 1-4 modes " << e[0] << ", " << e[1] << ", " << e[2]
                      << ", " << e[3] << " m");
    return e;
  };
  const double amplitude = 10e-6;
  const auto at_mode2 = errors("24e3");  // 24.1 kHz, the plant's second mode
  CHECK(at_mode2[0] > amplitude);
  CHECK(at_mode2[1] < 0.15 * amplitude);
  CHECK(at_mode2[2] < 0.15 * amplitude);
  CHECK(at_mode2[3] < 1e-9);
  const auto at_mode3 = errors("43e3");  // 43.0 kHz, the third
  CHECK(at_mode3[0] > amplitude);
  CHECK(at_mode3[1] > amplitude);
  CHECK(at_mode3[2] < 0.15 * amplitude);
  CHECK(at_mode3[3] < 1e-9);
  // Below the second mode every loop tracks, and more modes track better.
  const auto below = errors("5e3");
  for (int k = 0; k < 3; ++k)
    CHECK(below[static_cast<std::size_t>(k + 1)] < below[static_cast<std::size_t>(k)]);
  CHECK(below[0] < 0.1 * amplitude);
}
