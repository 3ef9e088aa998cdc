#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.integrator: dx/dt = u, y = x, x(0) = initial, no feedthrough") {
  BlockHarness h("math.integrator", {{"initial", 0.5}}, {3});
  CHECK(h.block().continuous_state_size() == 3);
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kContinuous);
  CHECK(h.state() == V{0.5, 0.5, 0.5});
  h.set_input("u", V{1.0, -2.0, 3.0});
  CHECK(h.derivatives(0.0) == V{1.0, -2.0, 3.0});
  h.state() = V{4.0, 5.0, 6.0};
  h.eval(1.0);
  CHECK(h.output("y") == V{4.0, 5.0, 6.0});
}

TEST_CASE("math.integrator: a list initial fixes the width") {
  BlockHarness h("math.integrator", {{"initial", V{1.0, 2.0}}});
  CHECK(h.block().inputs()[0].width == 2);
  CHECK(h.state() == V{1.0, 2.0});
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  CHECK(parameter_error("math.integrator", {{"initial", m}}).parameter() == "initial");
}
