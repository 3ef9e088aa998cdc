// Test plugin (tests/framework/cli/plugin_faults_test.cpp): blocks that fail at run time, to show
// that a plugin's C++ exception or non-finite output is a run failure naming the block.
#include <limits>
#include <stdexcept>

#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace {
using piezosim::NumberParam;
using piezosim::Param;
const NumberParam kAt = Param::number("at", "s", "time of the fault").defaults_to(0.01);
}  // namespace

/// y = u until t = at, then output() throws std::runtime_error.
class ThrowingBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"faulty.throws", "throws a std::runtime_error at t = at"}
        .input("u", 1, "-", "passed through")
        .output("y", 1, "-", "u")
        .param(kAt);
  }
  explicit ThrowingBlock(const piezosim::BlockArgs& a) : Block(a), at_(kAt.read(a)) {}
  void output(const piezosim::Context& ctx) const override {
    if (ctx.t >= at_) throw std::runtime_error("the faulty block's deliberate failure");
    out(0)[0] = in(0)[0];
  }

 private:
  double at_;
};
PZ_REGISTER_BLOCK(ThrowingBlock);

/// y = u until t = at, then NaN.
class NanBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"faulty.nan", "outputs NaN from t = at"}
        .input("u", 1, "-", "passed through")
        .output("y", 1, "-", "u, then NaN")
        .param(kAt);
  }
  explicit NanBlock(const piezosim::BlockArgs& a) : Block(a), at_(kAt.read(a)) {}
  void output(const piezosim::Context& ctx) const override {
    out(0)[0] = ctx.t >= at_ ? std::numeric_limits<double>::quiet_NaN() : in(0)[0];
  }

 private:
  double at_;
};
PZ_REGISTER_BLOCK(NanBlock);
