// math.expression: y = f(u1, …, un) for an expression written in the scenario, parsed once by
// muparser (Debian's libmuparser-dev).
#include <muParser.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// `expression` over the scalar inputs u1 … un, n the highest index it names (an index it skips
/// is an input nothing reads, still to be connected). muparser parses it and compiles it to
/// bytecode once, in the constructor (a trial evaluation), so a syntax error is a
/// ParameterError on `expression` at its column, and output() only copies the inputs into the
/// bound variables and runs the bytecode: nothing parsed, looked up or allocated per call.
/// The functions and operators are muparser's (sin, cos, exp, sqrt, abs, min, max, ^, ?:, …;
/// the constants _pi and _e, which muparser 2.3 rounds to 13 digits: write the digits).
class Expression final : public Block {
 public:
  static BlockDescription description();
  explicit Expression(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  // u1 … un, bound to the parser's variables (never resized); output() writes the inputs in.
  mutable std::vector<double> values_;
  mutable mu::Parser parser_;  // Eval() is not const; it changes no observable state
};

namespace {
const StringParam kExpression =
    Param::string("expression",
                  "y as a formula of u1, u2, … (muparser syntax), e.g. \"u1*sin(u2)\"")
        .required();

/// The index k of an input name "u<k>" (k ≥ 1, no leading zero), or 0 for any other name.
std::size_t input_index(const std::string& name) {
  if (name.size() < 2 || name[0] != 'u' || name[1] == '0') return 0;
  std::size_t k = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || k > 100000) return 0;
    k = 10 * k + static_cast<std::size_t>(name[i] - '0');
  }
  return k;
}
}  // namespace

BlockDescription Expression::description() {
  return BlockDescription{"math.expression",
                          "y = f(u1, …, un): a formula parsed once (muparser); n from the "
                          "formula."}
      .variadic_input("u1, u2, …", "", "scalar inputs, as many as the expression names")
      .output("y", 1, "", "the expression's value")
      .param(kExpression);
}

Expression::Expression(const BlockArgs& args) : Block(args) {
  const std::string& text = kExpression.read(args);
  try {
    parser_.SetExpr(text);
    std::size_t n = 0;
    for (const auto& [name, ignored] : parser_.GetUsedVar()) {
      (void)ignored;
      const std::size_t k = input_index(name);
      if (k == 0) {
        throw kExpression.error("names `" + name + "`, which is not an input",
                                "the inputs are u1, u2, …");
      }
      if (k > n) n = k;
    }
    values_.assign(n, 0.0);
    for (std::size_t k = 1; k <= n; ++k) {
      parser_.DefineVar(numbered_port("u", k), &values_[k - 1]);
      declare_input(numbered_port("u", k), 1, "", true);
    }
    parser_.Eval();  // parses and compiles now: errors here, bytecode for output()
  } catch (const mu::Parser::exception_type& e) {
    // muparser's message ends in its own 0-based " at position N"; the column is 1-based, at
    // most one past the end (an unfinished expression).
    std::string message = e.GetMsg();
    const std::size_t suffix = message.find(" at position ");
    if (suffix != std::string::npos) message.resize(suffix);
    const std::size_t column =
        std::min(static_cast<std::size_t>(e.GetPos() < 0 ? 0 : e.GetPos()) + 1, text.size() + 1);
    throw kExpression.error(
        message + " at column " + std::to_string(column) + " of \"" + text + "\"",
        "muparser syntax: + - * / ^, sin(), exp(), sqrt(), min(a, b), …");
  }
}

void Expression::output(const Context& ctx) const {
  (void)ctx;
  for (std::size_t k = 0; k < values_.size(); ++k) values_[k] = in(static_cast<int>(k))[0];
  out(0)[0] = parser_.Eval();
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Expression);
