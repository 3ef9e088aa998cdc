// What every trajectory source shares: outputs y, dy, dy/dt = ddy (ports 0, 1, 2) and the `unit`
// parameter, the SI unit of y, from which dy and ddy take theirs — so that run files and plots
// label the signals ("m", "m/s", "m/s^2") instead of leaving them without a unit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"

namespace piezosim::blocks {

class TrajectorySource : public Block {
 public:
  /// The width of y, dy and ddy (all three alike; kInferredWidth when the constructor sets it)
  /// and each one's one-line doc.
  struct Outputs {
    int width;
    std::string y;
    std::string dy;
    std::string ddy;
  };

  /// A source's description: the shared outputs y, dy and ddy, the source's own parameters,
  /// then the shared `unit` parameter (listed last by every source).
  static BlockDescription describe(std::string type, std::string doc, Outputs outputs,
                                   std::vector<ParamSpec> params) {
    BlockDescription d{std::move(type), std::move(doc)};
    d.output("y", outputs.width, "", std::move(outputs.y))
        .output("dy", outputs.width, "/s", std::move(outputs.dy))
        .output("ddy", outputs.width, "/s^2", std::move(outputs.ddy));
    for (auto& p : params) d.param(std::move(p));
    return d.param(unit_param());
  }

 protected:
  explicit TrajectorySource(const BlockArgs& args) : Block(args) {
    const std::string& unit = unit_param().read(args);
    set_output_unit(0, unit);
    set_output_unit(1, unit + "/s");
    set_output_unit(2, unit + "/s^2");
  }

 private:
  static const StringParam& unit_param() {
    static const StringParam kUnit =
        Param::string("unit", "SI unit of y (e.g. \"m\", \"V\"); dy and ddy are per s, per s^2")
            .defaults_to(std::string());
    return kUnit;
  }
};

}  // namespace piezosim::blocks
