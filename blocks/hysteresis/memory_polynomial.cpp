#include "blocks/hysteresis/memory_polynomial.hpp"

#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
const NumbersParam kAscending =
    Param::numbers("ascending", "m",
                   "ascending reference curve f_a: coefficients a_0, a_1, … in "
                   "increasing powers of v (Eq. (2.23); output unit per V^k)")
        .non_empty()
        .required();
const NumbersParam kDescending =
    Param::numbers("descending", "m",
                   "descending reference curve f_d: coefficients d_0, d_1, … in "
                   "increasing powers of v (Eq. (2.24))")
        .non_empty()
        .required();
}  // namespace

BlockDescription MemoryPolynomial::description() {
  return BlockDescription{
      "hysteresis.memory_polynomial",
      "Memory-based hysteresis model with linear mapping of polynomial reference curves, "
      "Eq. (2.11)–(2.24), open/closed memory allocation."}
      .input("u", 1, "V", "input voltage, inside `range`")
      .output("y", 1, "m", "displacement (the unit of the reference curves, e.g. µm)")
      .param(kAscending)
      .param(kDescending)
      .param(hysteresis::range_param_spec("V", "input range [v_min, v_max]: the threshold points"))
      .param(hysteresis::memory_units_param_spec())
      .param(hysteresis::allocation_param_spec())
      .plot_as("hysteresis");
}

MemoryPolynomial::MemoryPolynomial(const BlockArgs& args) : MemoryModelBlock(args, "u", "V") {
  const Parameters& params = *args.params;
  const hysteresis::MemoryParameters p = hysteresis::read_memory_parameters(params, false);
  const std::vector<double>& asc = kAscending.read(params);
  const std::vector<double>& desc = kDescending.read(params);
  hysteresis::check_increasing_polynomial("ascending", asc, p.v_min, p.v_max);
  hysteresis::check_increasing_polynomial("descending", desc, p.v_min, p.v_max);
  hysteresis::LinearMappingFamily family(asc, desc);
  // Threshold points on the ascending reference curve (its evaluated values, e.g.
  // f_a(100) = 14.000000000000002 for the reference cubic).
  const double x_min = family.f(+1, p.v_min);
  const double x_max = family.f(+1, p.v_max);
  set_machine(Machine(std::move(family), p.v_min, x_min, p.v_max, x_max, p.units, p.allocation),
              p.v_min, p.v_max);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::MemoryPolynomial);
