// math.lookup: a 1-D lookup table y = f(u) through the points (x_i, y_i), elementwise.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// With x_0 < x_1 < … < x_{n−1} and i the segment of u (x_i ≤ u < x_{i+1}, found by binary
/// search per call):
///   linear:  y = y_i + (u − x_i)·(y_{i+1} − y_i)/(x_{i+1} − x_i)
///   hold:    y = y_i                       (the last point at or left of u)
///   nearest: y = y_i if u − x_i < x_{i+1} − u, else y_{i+1}   (a tie takes the right point)
/// Outside [x_0, x_{n−1}] the table is clipped (y_0 below, y_{n−1} above), or with
/// extrapolation = "linear" continued along its first or last segment (linear interpolation
/// only: a held or nearest table has no slope to continue).
class Lookup final : public Block {
 public:
  static BlockDescription description();
  explicit Lookup(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  enum class Interpolation { kLinear, kHold, kNearest };
  double evaluate(double u) const;

  std::vector<double> x_;
  std::vector<double> y_;
  Interpolation interpolation_ = Interpolation::kLinear;
  bool extrapolate_ = false;
};

namespace {
const NumbersParam kX =
    Param::numbers("x", "", "breakpoints x_0 < x_1 < … (the input's values)").required();
const NumbersParam kY =
    Param::numbers("y", "", "table values y_i at the breakpoints (as many as x)").required();
const StringParam kInterpolation =
    Param::string("interpolation", "between breakpoints: linear, hold or nearest")
        .one_of({"linear", "hold", "nearest"})
        .defaults_to(std::string("linear"));
const StringParam kExtrapolation =
    Param::string("extrapolation",
                  "outside [x_0, x_{n−1}]: clip (end values) or linear (end segments)")
        .one_of({"clip", "linear"})
        .defaults_to(std::string("clip"));
}  // namespace

BlockDescription Lookup::description() {
  return BlockDescription{"math.lookup",
                          "1-D lookup table y = f(u) through (x, y): linear, hold or nearest, "
                          "clipped or linearly extrapolated at the ends."}
      .input("u", kInferredWidth, "", "table input (width inferred; each entry looked up)")
      .output("y", kInferredWidth, "", "table output")
      .param(kX)
      .param(kY)
      .param(kInterpolation)
      .param(kExtrapolation);
}

Lookup::Lookup(const BlockArgs& args) : Block(args), x_(kX.read(args)), y_(kY.read(args)) {
  if (x_.size() < 2) {
    throw kX.error("needs at least 2 breakpoints, got " + std::to_string(x_.size()),
                   "e.g. x = [0.0, 1.0], y = [0.0, 2.0]");
  }
  if (y_.size() != x_.size()) {
    throw kY.error("must have as many values as `x` (" + std::to_string(x_.size()) + "), got " +
                   std::to_string(y_.size()));
  }
  for (std::size_t i = 1; i < x_.size(); ++i) {
    if (!(x_[i - 1] < x_[i])) {
      throw kX.error("must be strictly increasing: x[" + std::to_string(i) + "] is not above x[" +
                         std::to_string(i - 1) + "]",
                     "sort the breakpoints (with their y) and merge repeated ones");
    }
  }
  const std::string& interpolation = kInterpolation.read(args);
  interpolation_ = interpolation == "hold"      ? Interpolation::kHold
                   : interpolation == "nearest" ? Interpolation::kNearest
                                                : Interpolation::kLinear;
  extrapolate_ = kExtrapolation.read(args) == "linear";
  if (extrapolate_ && interpolation_ != Interpolation::kLinear) {
    throw kExtrapolation.error("\"linear\" needs interpolation = \"linear\"",
                               "use extrapolation = \"clip\"");
  }
}

double Lookup::evaluate(double u) const {
  const std::size_t n = x_.size();
  if (!extrapolate_) {
    if (!(u > x_.front())) return y_.front();  // also u = x_0 (every rule gives y_0 there)
    if (!(u < x_.back())) return y_.back();
  }
  // Segment i with x_i ≤ u < x_{i+1}, kept inside [0, n − 2] for the end segments.
  const auto above = std::upper_bound(x_.begin(), x_.end(), u);
  std::size_t i = static_cast<std::size_t>(above - x_.begin());
  i = i == 0 ? 0 : std::min(i - 1, n - 2);
  switch (interpolation_) {
    case Interpolation::kHold:
      return y_[i];
    case Interpolation::kNearest:
      return u - x_[i] < x_[i + 1] - u ? y_[i] : y_[i + 1];
    case Interpolation::kLinear:
      break;
  }
  return y_[i] + (u - x_[i]) * (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
}

void Lookup::output(const Context& ctx) const {
  (void)ctx;
  const double* u = in(0);
  double* y = out(0);
  for (int j = 0, n = out_width(0); j < n; ++j) y[j] = evaluate(u[j]);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Lookup);
