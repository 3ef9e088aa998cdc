#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "framework/modal/modal_structure.hpp"
#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;

std::map<std::string, piezosim::ParamValue> c3(int modes) {
  return {{"length", 0.1},          {"diameter", 0.01}, {"density", 6000.0},
          {"youngs_modulus", 1e11}, {"tip_mass", 0.02}, {"tip_stiffness", 1e4},
          {"tip_damping", 0.05},    {"damping", 0.1},   {"modes", std::int64_t{modes}}};
}
}  // namespace

TEST_CASE("plant.rod: C3 block, state 2k, outputs y = Σφ_r(L)q_r, dy, x, linear dynamics") {
  BlockHarness h("plant.rod", c3(4));
  CHECK(h.block().continuous_state_size() == 8);
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  CHECK(h.output("x").size() == 8);
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  CHECK(a.rows() == 8);
  CHECK(b.rows() == 8);
  // First mode of C3: 7.3117 kHz (Table 5.1 / VALUES.md) is an eigenvalue of A (lightly damped).
  const Eigen::VectorXcd eig = a.eigenvalues();
  double nearest = 1e300;
  for (const auto& l : eig)
    nearest = std::min(nearest, std::abs(std::abs(l) - 2 * std::numbers::pi * 7311.7));
  CHECK(nearest < 2 * std::numbers::pi * 1.0);

  for (int i = 0; i < 8; ++i) h.state()[static_cast<std::size_t>(i)] = 0.1 * (i + 1);
  h.set_input("f", 2.0);
  h.eval(0.0);
  const std::vector<double> d = h.derivatives(0.0);
  Eigen::VectorXd x(8);
  for (int i = 0; i < 8; ++i) x(i) = 0.1 * (i + 1);
  const Eigen::VectorXd expected = a * x + b * 2.0;
  for (int i = 0; i < 8; ++i)
    CHECK(d[static_cast<std::size_t>(i)] == doctest::Approx(expected(i)).epsilon(1e-13));
  // y = Σ φ_r(L) q_r with C3's φ_r(L) (VALUES.md) and dy the same over q̇.
  const double tip[4] = {5.067837, -3.298623, 2.132826, -1.525118};
  double y = 0.0, dy = 0.0;
  for (int r = 0; r < 4; ++r) {
    y += tip[r] * x(r);
    dy += tip[r] * x(4 + r);
  }
  CHECK(h.out("y") == doctest::Approx(y).epsilon(1e-6));
  CHECK(h.out("dy") == doctest::Approx(dy).epsilon(1e-6));
  CHECK(h.output("x")[7] == 0.8);
}

TEST_CASE("plant.rod: static compliance of the truncated model approaches 1/(k + EA/L)") {
  // Steady state of A x + B f = 0: y = C(−A⁻¹)B f = Σ φ_r(L)²/ω_r² f (truncated modal sum).
  BlockHarness h("plant.rod", c3(32));
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  const auto* structure = dynamic_cast<const piezosim::modal::ModalStructure*>(&h.block());
  REQUIRE(structure != nullptr);
  const Eigen::RowVectorXd c = structure->modal_model().displacement_row();
  const double compliance = (c * a.fullPivLu().solve(-b))(0, 0);
  const double ea = 1e11 * std::numbers::pi * 1e-4 / 4.0;
  const double exact = 1.0 / (1e4 + ea / 0.1);
  CHECK(compliance < exact);  // a truncated sum of positive terms
  // The omitted terms are ≈ (2/π²) L/EA / (r − ½)² each (φ_r(L)² ≈ 2/(ρ_l L), ω_r ≈ (r − ½)πc/L
  // at high r): about 2/(π²·31.5) ≈ 0.6 % of L/EA for 32 modes.
  CHECK(compliance == doctest::Approx(exact).epsilon(1e-2));
  CHECK(exact - compliance < 2.0 / (std::numbers::pi * std::numbers::pi * 31.0) * 0.1 / ea);
}

TEST_CASE("plant.rod: the cross-section is given once, as area or diameter") {
  auto both = c3(2);
  both["area"] = 1e-4;
  CHECK(parameter_error("plant.rod", both).parameter() == "diameter");
  auto none = c3(2);
  none.erase("diameter");
  CHECK(parameter_error("plant.rod", none).parameter() == "area");
  // area and diameter describe the same rod.
  auto by_area = c3(2);
  by_area.erase("diameter");
  by_area["area"] = std::numbers::pi * 1e-4 / 4.0;
  BlockHarness h1("plant.rod", c3(2));
  BlockHarness h2("plant.rod", by_area);
  Eigen::MatrixXd a1, b1, a2, b2;
  h1.block().linear_dynamics(&a1, &b1);
  h2.block().linear_dynamics(&a2, &b2);
  CHECK((a1 - a2).norm() <= 1e-12 * a1.norm());
}
