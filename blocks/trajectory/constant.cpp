#include "blocks/trajectory/constant.hpp"

#include <algorithm>
#include <string>

#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
constexpr int kY = 0;
constexpr int kDy = 1;
constexpr int kDdy = 2;
}  // namespace

BlockDescription ConstantTrajectory::description() {
  BlockDescription d;
  d.type = "trajectory.constant";
  d.doc = "A constant value (a number, or a list for a vector output); its derivatives are zero.";
  d.output("y", kInferredWidth, "", "the value (width = number of entries of `value`)")
      .output("dy", kInferredWidth, "/s", "first time derivative: zero")
      .output("ddy", kInferredWidth, "/s^2", "second time derivative: zero")
      .param(Param::matrix("value", "", "the value: a number, or a list for a vector output")
                 .required()
                 .non_empty());
  d.param(TrajectorySource::unit_param());
  return d;
}

ConstantTrajectory::ConstantTrajectory(const BlockArgs& args) : TrajectorySource(args) {
  const Eigen::MatrixXd& v = args.params->matrix("value");
  if (v.rows() != 1 && v.cols() != 1) {
    throw ParameterError("value",
                         "must be a number or a list, got a " + std::to_string(v.rows()) + "×" +
                             std::to_string(v.cols()) + " matrix",
                         "write a single list of values, e.g. value = [1.0, 2.0]");
  }
  value_.assign(v.data(), v.data() + v.size());
  const int width = static_cast<int>(value_.size());
  for (int port : {kY, kDy, kDdy}) set_output_width(port, width);
  set_sample_time(SampleTime::constant());
}

void ConstantTrajectory::output(const Context& ctx) {
  (void)ctx;
  std::copy(value_.begin(), value_.end(), out(kY));
  std::fill_n(out(kDy), value_.size(), 0.0);
  std::fill_n(out(kDdy), value_.size(), 0.0);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ConstantTrajectory);
