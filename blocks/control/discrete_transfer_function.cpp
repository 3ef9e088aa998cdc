// control.discrete_transfer_function: y = H(z)·u with H given by its coefficients in z⁻¹.
#include <string>
#include <vector>

#include "blocks/control/direct_form_filter.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// H(z) = (num_0 + num_1 z⁻¹ + …)/(den_0 + den_1 z⁻¹ + …), normalised by den_0 ≠ 0, realised
/// in direct form II transposed (blocks/control/direct_form_filter.hpp) at the hits of
/// `period`, held in between, at rest (zero state) at the start. E.g. num = [b], den = [1, −a]
/// is y_k = a·y_{k−1} + b·u_k. With num_0 = 0 the output does not depend on the present input
/// (no feedthrough), so such a block breaks an algebraic loop.
class DiscreteTransferFunction final : public DirectFormFilterBlock {
 public:
  static BlockDescription description();
  explicit DiscreteTransferFunction(const BlockArgs& args);
};

namespace {
const NumbersParam kNum =
    Param::numbers("num", "", "numerator coefficients, in powers of z⁻¹ from z⁰")
        .required()
        .non_empty();
const NumbersParam kDen = Param::numbers("den", "",
                                         "denominator coefficients, in powers of z⁻¹ "
                                         "from z⁰ (den[0] ≠ 0)")
                              .required()
                              .non_empty();
const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
}  // namespace

BlockDescription DiscreteTransferFunction::description() {
  return BlockDescription{"control.discrete_transfer_function",
                          "y = H(z)·u, H = num(z⁻¹)/den(z⁻¹), direct form II transposed at "
                          "`period`; held between hits."}
      .input("u", 1, "", "input, sampled at the hits")
      .output("y", 1, "", "filtered output, held between hits")
      .param(kNum)
      .param(kDen)
      .param(kPeriod)
      .param(kOffset);
}

DiscreteTransferFunction::DiscreteTransferFunction(const BlockArgs& args)
    : DirectFormFilterBlock(args) {
  std::vector<double> b = kNum.read(args);
  std::vector<double> a = kDen.read(args);
  if (a.empty() || a[0] == 0.0) {
    throw kDen.error("den[0] must not be 0 (H would not be causal)", "e.g. den = [1.0, -0.5]");
  }
  const double a0 = a[0];
  for (double& v : b) v /= a0;
  for (double& v : a) v /= a0;
  filter_ = DirectFormFilter(std::move(b), std::move(a));
  mutable_inputs()[0].feedthrough = filter_.numerator()[0] != 0.0;
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::DiscreteTransferFunction);
