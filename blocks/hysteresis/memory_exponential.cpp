#include "blocks/hysteresis/memory_exponential.hpp"

#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
const NumberParam kAAscending =
    Param::number("a_ascending", "1", "shape a of ascending curves (paper: 0.37)").required();
const NumberParam kTauAscending =
    Param::number("tau_ascending", "1/V", "shape τ of ascending curves (paper: -0.019)").required();
const NumberParam kADescending =
    Param::number("a_descending", "1", "shape a of descending curves (paper: 0.58)").required();
const NumberParam kTauDescending =
    Param::number("tau_descending", "1/V", "shape τ of descending curves (paper: 0.0074)")
        .required();
}  // namespace

BlockDescription MemoryExponential::description() {
  return BlockDescription{
      "hysteresis.memory_exponential",
      "Memory-based hysteresis model with exponential mapping between turning points, "
      "Eq. (2.6)–(2.10), open/closed memory allocation."}
      .input("u", 1, "V", "input voltage, inside `range`")
      .output("y", 1, "m", "displacement (the unit of `output_range`, e.g. µm)")
      .param(kAAscending)
      .param(kTauAscending)
      .param(kADescending)
      .param(kTauDescending)
      .param(hysteresis::range_param_spec("V", "input range [v_min, v_max]: the threshold points"))
      .param(hysteresis::output_range_param_spec(
          "m", "output at the threshold points [x_min, x_max] (e.g. µm)"))
      .param(hysteresis::memory_units_param_spec())
      .param(hysteresis::allocation_param_spec())
      .plot_as("hysteresis");
}

MemoryExponential::MemoryExponential(const BlockArgs& args) : MemoryModelBlock(args, "u", "V") {
  const Parameters& params = *args.params;
  const hysteresis::MemoryParameters p = hysteresis::read_memory_parameters(params, true);
  const double a_asc = kAAscending.read(params);
  const double tau_asc = kTauAscending.read(params);
  const double a_desc = kADescending.read(params);
  const double tau_desc = kTauDescending.read(params);
  const double width = p.v_max - p.v_min;
  hysteresis::check_exponential_shape("a_ascending", a_asc, tau_asc, width, +1, "V");
  hysteresis::check_exponential_shape("a_descending", a_desc, tau_desc, width, -1, "V");
  set_machine(Machine(hysteresis::ExponentialMappingFamily(a_asc, tau_asc, a_desc, tau_desc),
                      p.v_min, p.x_min, p.v_max, p.x_max, p.units, p.allocation),
              p.v_min, p.v_max);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::MemoryExponential);
