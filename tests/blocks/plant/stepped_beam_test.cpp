#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "framework/modal/modal_structure.hpp"
#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using Values = std::map<std::string, piezosim::ParamValue>;
using V = std::vector<double>;

// Table 6.1, discontinuous model, ratio form.
Values table_6_1() {
  return {{"lengths", V{315.0e-6, 35.0e-6, 135.9e-6}},
          {"mass_over_rigidity", V{7914.5, 23130.4, 13461.5}},
          {"rigidity_ratios", V{0.1966, 0.2260}},
          {"modes", std::int64_t{3}},
          {"modal_input", V{1.0, 1.0, 1.0}}};
}

double static_gain(const piezosim::Block& block) {
  Eigen::MatrixXd a, b;
  REQUIRE(block.linear_dynamics(&a, &b));
  const auto* s = dynamic_cast<const piezosim::modal::ModalStructure*>(&block);
  REQUIRE(s != nullptr);
  return (s->modal_model().displacement_row() * a.fullPivLu().solve(-b))(0, 0);
}
}  // namespace

TEST_CASE("plant.stepped_beam: Table 6.1 ratio form, frequencies are eigenvalues of A") {
  BlockHarness h("plant.stepped_beam", table_6_1());
  CHECK(h.block().continuous_state_size() == 6);
  CHECK(h.output("x").size() == 6);
  const auto* s = dynamic_cast<const piezosim::modal::ModalStructure*>(&h.block());
  REQUIRE(s != nullptr);
  CHECK_FALSE(s->absolute_masses());
  const auto table = s->mode_table(11);
  // The library's values for this set (tests/framework/modal/stepped_beam_test.cpp): the first
  // three within 5 % of the measured 52.3, 203.0, 382.5 kHz.
  CHECK(table.frequencies(0) == doctest::Approx(52.3e3).epsilon(0.05));
  CHECK(table.frequencies(1) == doctest::Approx(203.0e3).epsilon(0.05));
  CHECK(table.frequencies(2) == doctest::Approx(382.5e3).epsilon(0.05));
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  const Eigen::VectorXcd eig = a.eigenvalues();  // undamped: ±jω_r
  for (int r = 0; r < 3; ++r) {
    double nearest = 1e300;
    for (const auto& l : eig)
      nearest = std::min(nearest, std::abs(l.imag() - 2 * std::numbers::pi * table.frequencies(r)));
    CHECK(nearest < 1e-6 * table.frequencies(r));
  }
  // The output is the tip deflection: y = Σ φ_r(L) q_r.
  for (int i = 0; i < 6; ++i) h.state()[static_cast<std::size_t>(i)] = (i < 3 ? 1.0 : 0.0);
  h.eval(0.0);
  CHECK(h.out("y") == doctest::Approx(table.shapes.col(10).sum()).epsilon(1e-12));
}

TEST_CASE("plant.stepped_beam: the piezo moment at l_1 bends the beam as M l_1 (L − l_1/2)/EI") {
  // Two segments of one material, the layer over the first: the static tip deflection of a
  // cantilever under an end moment M at l_1 is M l_1²/(2EI) + (M l_1/EI)(L − l_1).
  const double ei = 2e-10, m = 1.2e-6, l1 = 300e-6, l2 = 200e-6;
  const double wp = 100e-6, tp = 3.5e-6, ep = 2e11, d31 = -5e-12, tb = 4e-6;
  Values v = {{"lengths", V{l1, l2}},
              {"mass_per_length", V{m, m}},
              {"flexural_rigidity", V{ei, ei}},
              {"modes", std::int64_t{40}},
              {"piezo_width", wp},
              {"piezo_thickness", tp},
              {"piezo_youngs_modulus", ep},
              {"d31", d31},
              {"substrate_thickness", tb}};
  BlockHarness h("plant.stepped_beam", v);
  const double moment = 0.5 * wp * ep * d31 * (tb + tp);  // Eq. (6.2) per volt
  const double l = l1 + l2;
  const double exact = moment * l1 * (l - l1 / 2.0) / ei;
  CHECK(static_gain(h.block()) == doctest::Approx(exact).epsilon(2e-3));
}

TEST_CASE("plant.stepped_beam: parameter errors name the parameter") {
  Values v = table_6_1();
  v["rigidity_ratios"] = V{0.2};
  CHECK(parameter_error("plant.stepped_beam", v).parameter() == "rigidity_ratios");
  v = table_6_1();
  v["ends"] = std::string("clamped-glued");
  CHECK(parameter_error("plant.stepped_beam", v).parameter() == "ends");
  v = table_6_1();
  v["tip_mass"] = 1e-12;
  CHECK(parameter_error("plant.stepped_beam", v).parameter() == "tip_mass");
  v = table_6_1();
  v.erase("modal_input");
  v["piezo_width"] = 1e-4;
  CHECK(parameter_error("plant.stepped_beam", v).parameter() == "piezo_thickness");
  v = table_6_1();
  v["modal_damping"] = V{0.01, 0.02};
  CHECK(parameter_error("plant.stepped_beam", v).parameter() == "modal_damping");
}

TEST_CASE("plant.stepped_beam: tip_mass_ratio lowers the frequencies, modal damping is 2ζω") {
  Values v = table_6_1();
  v["modal_damping"] = V{0.01};
  BlockHarness bare("plant.stepped_beam", v);
  v["tip_mass_ratio"] = 0.05;
  BlockHarness loaded("plant.stepped_beam", v);
  const auto* s0 = dynamic_cast<const piezosim::modal::ModalStructure*>(&bare.block());
  const auto* s1 = dynamic_cast<const piezosim::modal::ModalStructure*>(&loaded.block());
  for (int r = 0; r < 3; ++r) {
    CHECK(s1->modal_model().omega(r) < s0->modal_model().omega(r));
    CHECK(s0->modal_model().damping(r, r) ==
          doctest::Approx(0.02 * s0->modal_model().omega(r)).epsilon(1e-14));
  }
}
