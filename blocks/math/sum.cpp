// math.sum: y = Σ_i sign_i·u_i, elementwise, one input per character of `signs`.
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// `signs = "+-"` declares inputs u1, u2 and computes y = u1 − u2. Every input's width is
/// inferred from its driver and all must agree (checked in finalize_widths()).
class Sum final : public Block {
 public:
  static BlockDescription description();
  explicit Sum(const BlockArgs& args);

  void finalize_widths() override;
  void output(const Context& ctx) const override;

 private:
  /// Inputs wider than one: out of line, so that the scalar case needs no saved registers.
  [[gnu::noinline]] void output_vector() const;

  std::vector<double> signs_;  // +1 or −1 per input
};

namespace {
const StringParam kSigns =
    Param::string("signs", "one '+' or '-' per input, e.g. \"+-\" for u1 − u2")
        .defaults_to(std::string("++"));
}  // namespace

BlockDescription Sum::description() {
  return BlockDescription{"math.sum",
                          "y = ±u1 ±u2 ± …, elementwise; one input per character of `signs`."}
      .variadic_input("u1, u2, …", "", "inputs, one per sign (all of the same inferred width)")
      .output("y", kInferredWidth, "", "the signed sum (width of the inputs)")
      .param(kSigns);
}

Sum::Sum(const BlockArgs& args) : Block(args) {
  const std::string& signs = kSigns.read(args);
  if (signs.empty()) {
    throw kSigns.error("must have at least one character", "write e.g. \"+-\"");
  }
  for (std::size_t i = 0; i < signs.size(); ++i) {
    if (signs[i] != '+' && signs[i] != '-') {
      throw kSigns.error(std::string("character ") + std::to_string(i + 1) + " is '" + signs[i] +
                             "'; only '+' and '-' are allowed",
                         "write one '+' or '-' per input, e.g. \"+-\"");
    }
    signs_.push_back(signs[i] == '+' ? 1.0 : -1.0);
    declare_input(numbered_port("u", i + 1), kInferredWidth, "", true);
  }
}

void Sum::finalize_widths() {
  const int width = in_width(0);
  for (int i = 1; i < static_cast<int>(signs_.size()); ++i) {
    if (in_width(i) != width) {
      throw kSigns.error("inputs must have the same width, but u1 has " + std::to_string(width) +
                             " and u" + std::to_string(i + 1) + " has " +
                             std::to_string(in_width(i)),
                         "connect signals of equal width, or use math.mux/demux");
    }
  }
  set_output_width(0, width);
}

void Sum::output(const Context& ctx) const {
  (void)ctx;
  if (out_width(0) != 1) {
    output_vector();
    return;
  }
  // Scalars, the common case: one register, no reload of y after each store (it may alias
  // an input as far as the compiler knows). Same operations in the same order as below.
  const double* signs = signs_.data();
  double sum = signs[0] * in(0)[0];
  for (std::size_t i = 1; i < signs_.size(); ++i) sum += signs[i] * in(static_cast<int>(i))[0];
  out(0)[0] = sum;
}

void Sum::output_vector() const {
  double* y = out(0);
  const int width = out_width(0);
  const double* u0 = in(0);
  for (int j = 0; j < width; ++j) y[j] = signs_[0] * u0[j];
  for (std::size_t i = 1; i < signs_.size(); ++i) {
    const double* u = in(static_cast<int>(i));
    const double s = signs_[i];
    for (int j = 0; j < width; ++j) y[j] += s * u[j];
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Sum);
