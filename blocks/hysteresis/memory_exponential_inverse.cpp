#include "blocks/hysteresis/memory_exponential_inverse.hpp"

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription MemoryExponentialInverse::description() {
  BlockDescription d;
  d.type = "hysteresis.memory_exponential_inverse";
  d.doc =
      "Inverse memory-based hysteresis model (exponential mapping, Eq. (2.25)–(2.28)) for "
      "feedforward compensation.";
  d.input("y", 1, "m", "desired displacement, inside `range` (e.g. µm)")
      .output("u", 1, "V", "voltage that produces it, inside `output_range`")
      .param(
          Param::number("a_ascending", "1", "shape a' of ascending inverse curves (paper: -0.46)")
              .required())
      .param(Param::number("tau_ascending", "1/m",
                           "shape τ' of ascending inverse curves, per displacement unit "
                           "(paper: -0.20)")
                 .required())
      .param(
          Param::number("a_descending", "1", "shape a' of descending inverse curves (paper: -0.68)")
              .required())
      .param(Param::number("tau_descending", "1/m",
                           "shape τ' of descending inverse curves, per displacement unit "
                           "(paper: 0.18)")
                 .required())
      .param(hysteresis::range_param_spec("m", "displacement range [x_min, x_max] it reads"))
      .param(hysteresis::output_range_param_spec("V", "voltage range [v_min, v_max] it writes"))
      .param(hysteresis::memory_units_param_spec())
      .param(hysteresis::allocation_param_spec());
  return d;
}

MemoryExponentialInverse::MemoryExponentialInverse(const BlockArgs& args)
    : MemoryModelBlock(args, "y", "(range unit)") {
  const Parameters& params = *args.params;
  const hysteresis::MemoryParameters p = hysteresis::read_memory_parameters(params, true);
  const double a_asc = params.number("a_ascending");
  const double tau_asc = params.number("tau_ascending");
  const double a_desc = params.number("a_descending");
  const double tau_desc = params.number("tau_descending");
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
