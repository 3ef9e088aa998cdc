// math.demux: splits u into y1, y2, … of the given widths.
#include <algorithm>
#include <cmath>
#include <string>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// `widths = [2, 1]` declares y1 (width 2) and y2 (width 1); u must have width 3.
class Demux final : public Block {
 public:
  static BlockDescription description();
  explicit Demux(const BlockArgs& args);

  void output(const Context& ctx) const override;
};

namespace {
const NumbersParam kWidths =
    Param::numbers("widths", "1", "width of each output, e.g. [1, 1] for two scalars")
        .required()
        .non_empty()
        .at_least(1);
}  // namespace

BlockDescription Demux::description() {
  return BlockDescription{"math.demux",
                          "Splits u into consecutive pieces y1, y2, … of the given widths."}
      .input("u", kInferredWidth, "", "the vector to split (width = sum of `widths`)")
      .variadic_output("y1, y2, …", "", "the pieces, in order")
      .param(kWidths);
}

Demux::Demux(const BlockArgs& args) : Block(args) {
  const std::vector<double>& w = kWidths.read(args);
  int total = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] != std::floor(w[i]) || w[i] < 1 || w[i] > 1e9) {
      throw kWidths.error("element " + std::to_string(i) + " must be a whole number >= 1");
    }
    const int width = static_cast<int>(w[i]);
    declare_output(numbered_port("y", i + 1), width, "");
    total += width;
  }
  set_input_width(0, total);
}

void Demux::output(const Context& ctx) const {
  (void)ctx;
  const double* u = in(0);
  for (int i = 0, n = static_cast<int>(outputs().size()); i < n; ++i) {
    std::copy_n(u, out_width(i), out(i));
    u += out_width(i);
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Demux);
