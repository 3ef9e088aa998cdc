// trajectory.constant: a constant value, a number or a vector.
#include <algorithm>
#include <string>
#include <vector>

#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = value, dy = ddy = 0. Its sample time is constant: the engine may evaluate it once.
class ConstantTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit ConstantTrajectory(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  std::vector<double> value_;
};

namespace {
constexpr int kY = 0;
constexpr int kDy = 1;
constexpr int kDdy = 2;
}  // namespace

namespace {
const MatrixParam kValue =
    Param::matrix("value", "", "the value: a number, or a list for a vector output")
        .required()
        .non_empty();
}  // namespace

BlockDescription ConstantTrajectory::description() {
  return describe(
      "trajectory.constant",
      "A constant value (a number, or a list for a vector output); its derivatives are zero.",
      {kInferredWidth, "the value (width = number of entries of `value`)",
       "first time derivative: zero", "second time derivative: zero"},
      {kValue});
}

ConstantTrajectory::ConstantTrajectory(const BlockArgs& args) : TrajectorySource(args) {
  const Eigen::MatrixXd& v = kValue.read(args);
  if (v.rows() != 1 && v.cols() != 1) {
    throw kValue.error("must be a number or a list, got a " + std::to_string(v.rows()) + "×" +
                           std::to_string(v.cols()) + " matrix",
                       "write a single list of values, e.g. value = [1.0, 2.0]");
  }
  value_.assign(v.data(), v.data() + v.size());
  const int width = static_cast<int>(value_.size());
  for (int port : {kY, kDy, kDdy}) set_output_width(port, width);
  set_sample_time(SampleTime::constant());
}

void ConstantTrajectory::output(const Context& ctx) const {
  (void)ctx;
  std::copy(value_.begin(), value_.end(), out(kY));
  std::fill_n(out(kDy), value_.size(), 0.0);
  std::fill_n(out(kDdy), value_.size(), 0.0);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ConstantTrajectory);
