#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::ParamValue;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
}  // namespace

TEST_CASE("trajectory.constant: a number gives a scalar, a list a vector, derivatives zero") {
  BlockHarness scalar("trajectory.constant", {{"value", 2.5}});
  scalar.eval(7.0);
  CHECK(scalar.out("y") == 2.5);
  CHECK(scalar.out("dy") == 0.0);
  CHECK(scalar.out("ddy") == 0.0);
  CHECK(scalar.block().sample_time().kind == SampleTime::Kind::kConstant);

  BlockHarness vec("trajectory.constant", {{"value", std::vector<double>{1.0, -2.0, 3.0}}});
  vec.eval(0.0);
  CHECK(vec.output("y") == std::vector<double>{1.0, -2.0, 3.0});
  CHECK(vec.output("ddy") == std::vector<double>{0.0, 0.0, 0.0});
}

TEST_CASE("trajectory.constant: a 2×2 matrix value is rejected naming `value`") {
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  CHECK(parameter_error("trajectory.constant", {{"value", m}}).parameter() == "value");
  CHECK(parameter_error("trajectory.constant", {}).parameter() == "value");  // required
}
