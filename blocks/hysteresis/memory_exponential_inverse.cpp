#include "blocks/hysteresis/memory_exponential_inverse.hpp"

#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
const NumberParam kAAscending =
    Param::number("a_ascending", "1", "shape a' of ascending inverse curves (paper: -0.46)")
        .required();
const NumberParam kTauAscending =
    Param::number("tau_ascending", "1/m",
                  "shape τ' of ascending inverse curves, per displacement unit "
                  "(paper: -0.20)")
        .required();
const NumberParam kADescending =
    Param::number("a_descending", "1", "shape a' of descending inverse curves (paper: -0.68)")
        .required();
const NumberParam kTauDescending =
    Param::number("tau_descending", "1/m",
                  "shape τ' of descending inverse curves, per displacement unit "
                  "(paper: 0.18)")
        .required();
}  // namespace

BlockDescription MemoryExponentialInverse::description() {
  return BlockDescription{
      "hysteresis.memory_exponential_inverse",
      "Inverse memory-based hysteresis model (exponential mapping, Eq. (2.25)–(2.28)) for "
      "feedforward compensation."}
      .input("y", 1, "m", "desired displacement, inside `range` (e.g. µm)")
      .output("u", 1, "V", "voltage that produces it, inside `output_range`")
      .param(kAAscending)
      .param(kTauAscending)
      .param(kADescending)
      .param(kTauDescending)
      .param(hysteresis::range_param_spec("m", "displacement range [x_min, x_max] it reads"))
      .param(hysteresis::output_range_param_spec("V", "voltage range [v_min, v_max] it writes"))
      .param(hysteresis::memory_units_param_spec())
      .param(hysteresis::allocation_param_spec())
      .plot_as("hysteresis");
}

MemoryExponentialInverse::MemoryExponentialInverse(const BlockArgs& args)
    : MemoryModelBlock(args, "y", "(range unit)") {
  const Parameters& params = *args.params;
  const hysteresis::MemoryParameters p = hysteresis::read_memory_parameters(params, true);
  const double a_asc = kAAscending.read(params);
  const double tau_asc = kTauAscending.read(params);
  const double a_desc = kADescending.read(params);
  const double tau_desc = kTauDescending.read(params);
  const double width = p.v_max - p.v_min;  // the displacement range read
  hysteresis::check_exponential_shape("a_ascending", a_asc, tau_asc, width, +1, "(range unit)");
  hysteresis::check_exponential_shape("a_descending", a_desc, tau_desc, width, -1, "(range unit)");
  // The machine's "input" is the displacement and its "output" the voltage (Eq. (2.25)–(2.26)).
  set_machine(Machine(hysteresis::ExponentialMappingFamily(a_asc, tau_asc, a_desc, tau_desc),
                      p.v_min, p.x_min, p.v_max, p.x_max, p.units, p.allocation),
              p.v_min, p.v_max);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::MemoryExponentialInverse);
