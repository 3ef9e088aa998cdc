// What every trajectory source shares: outputs y, dy, dy/dt = ddy (ports 0, 1, 2) and the `unit`
// parameter, the SI unit of y, from which dy and ddy take theirs — so that run files and plots
// label the signals ("m", "m/s", "m/s^2") instead of leaving them without a unit.
#pragma once

#include <string>

#include "framework/block.hpp"

namespace piezosim::blocks {

class TrajectorySource : public Block {
 public:
  /// Declare it in the description of every source.
  static ParamSpec unit_param() {
    return Param::string("unit", "SI unit of y (e.g. \"m\", \"V\"); dy and ddy are per s, per s^2")
        .defaults_to(std::string());
  }

 protected:
  explicit TrajectorySource(const BlockArgs& args) : Block(args) {
    const std::string unit = args.params->string("unit");
    set_output_unit(0, unit);
    set_output_unit(1, unit + "/s");
    set_output_unit(2, unit + "/s^2");
  }
};

}  // namespace piezosim::blocks
