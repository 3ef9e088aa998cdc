// math.mux: concatenates u1, u2, … into one vector y.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// `widths = [2, 1]` declares u1 (width 2) and u2 (width 1); without `widths`, `inputs`
/// declares that many inputs of inferred width. y has the sum of the input widths.
class Mux final : public Block {
 public:
  static BlockDescription description();
  explicit Mux(const BlockArgs& args);

  void finalize_widths() override;
  void output(const Context& ctx) const override;
};

namespace {
// Limits a typo cannot blow through (inputs = 1e6 would declare a million ports before any
// connection is checked): far above any diagram's needs, and y's width stays an int.
constexpr std::int64_t kMaxInputs = 4096;
constexpr std::int64_t kMaxWidth = 1'000'000;

const IntegerParam kInputs = Param::integer("inputs", "1", "number of inputs, of inferred widths")
                                 .at_least(1)
                                 .at_most(static_cast<double>(kMaxInputs))
                                 .defaults_to(std::int64_t{2});
const NumbersParam kWidths =
    Param::numbers("widths", "1", "width of each input; when given, overrides `inputs`")
        .at_least(1)
        .at_most(static_cast<double>(kMaxWidth));
}  // namespace

BlockDescription Mux::description() {
  return BlockDescription{"math.mux", "Concatenates the inputs u1, u2, … into y = [u1; u2; …]."}
      .variadic_input("u1, u2, …", "", "inputs, in the order they appear in y")
      .output("y", kInferredWidth, "", "the concatenation (width = sum of the input widths)")
      .param(kInputs)
      .param(kWidths);
}

Mux::Mux(const BlockArgs& args) : Block(args) {
  std::vector<int> widths;
  if (kWidths.given(args)) {
    const std::vector<double>& w = kWidths.read(args);
    if (w.empty()) throw kWidths.error("must not be empty", "e.g. widths = [1, 2]");
    if (w.size() > static_cast<std::size_t>(kMaxInputs)) {
      throw kWidths.error("declares " + std::to_string(w.size()) + " inputs; a mux takes at most " +
                              std::to_string(kMaxInputs),
                          "mux the signals in stages (a mux of muxes)");
    }
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] != std::floor(w[i]) || w[i] < 1 || w[i] > static_cast<double>(kMaxWidth)) {
        throw kWidths.error("element " + std::to_string(i) + " must be a whole number >= 1");
      }
      widths.push_back(static_cast<int>(w[i]));
    }
  } else {
    widths.assign(static_cast<std::size_t>(kInputs.read(args)), kInferredWidth);
  }
  for (std::size_t i = 0; i < widths.size(); ++i) {
    declare_input(numbered_port("u", i + 1), widths[i], "", true);
  }
}

void Mux::finalize_widths() {
  std::int64_t total = 0;  // 4096 inputs of up to 10^6 entries each: summed in 64 bits
  for (const auto& port : inputs()) total += port.width;
  if (total > kMaxWidth) {
    throw kWidths.error("y would have " + std::to_string(total) +
                            " entries; a mux output has "
                            "at most " +
                            std::to_string(kMaxWidth),
                        "mux fewer or narrower signals");
  }
  set_output_width(0, static_cast<int>(total));
}

void Mux::output(const Context& ctx) const {
  (void)ctx;
  double* y = out(0);
  for (int i = 0, n = static_cast<int>(inputs().size()); i < n; ++i) {
    y = std::copy_n(in(i), in_width(i), y);
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Mux);
