// plant.xy_stage: the parallel-kinematics XY stage of Eq. (3.9), with linear cross-coupling.
#include <array>
#include <string>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Eq. (3.9) with the coupling operators taken linear, C_yx{y} = b_yx·y and C_xy{x} = b_xy·x:
///   ẍ + 2ζx ωnx ẋ + ωnx² x = ωnx² (ax·ux + b_yx·y + wx)
///   ÿ + 2ζy ωny ẏ + ωny² y = ωny² (ay·uy + b_xy·x + wy)
/// States (x, ẋ, y, ẏ); the outputs are states, so no input feeds through.
class XyStage final : public Block {
 public:
  static BlockDescription description();
  explicit XyStage(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  /// One axis' coefficients: q̈ = wn2·(gain·u + coupling·other + w − q) − two_zeta_wn·q̇.
  struct Axis {
    double wn2;
    double two_zeta_wn;
    double gain;
    double coupling;  // b of the other axis' position in this axis' equation
  };
  std::array<Axis, 2> axes_{};
  double x0_;
  double y0_;
};

namespace {
constexpr int kUx = 0;
constexpr int kUy = 1;
constexpr int kWx = 2;
constexpr int kWy = 3;

const MatrixParam kWn =
    Param::matrix("wn", "rad/s", "natural frequency ωn: one number for both axes, or [x, y]")
        .positive()
        .defaults_to(Eigen::MatrixXd::Constant(1, 1, 2700.0));
const MatrixParam kZeta =
    Param::matrix("zeta", "1", "damping ratio ζ: one number for both axes, or [x, y]")
        .non_negative()
        .defaults_to(Eigen::MatrixXd::Constant(1, 1, 3.0));
const MatrixParam kGain =
    Param::matrix("gain", "m/V", "static gain a of the drive: one number for both axes, or [x, y]")
        .defaults_to(Eigen::MatrixXd::Constant(1, 1, 1e-6));
const NumbersParam kCoupling =
    Param::numbers(
        "coupling", "1",
        "[b_yx, b_xy]: y's share in x's equation, x's share in y's (about 0.003, §3.4.2)")
        .of_length(2)
        .defaults_to(std::vector<double>{0.0, 0.0});
const NumberParam kX0 = Param::number("x0", "m", "initial position x").defaults_to(0.0);
const NumberParam kY0 = Param::number("y0", "m", "initial position y").defaults_to(0.0);

/// Entry `axis` (0 = x, 1 = y) of a parameter given as one number or as [x, y].
double per_axis(const MatrixParam& param, const BlockArgs& args, int axis) {
  const Eigen::MatrixXd& m = param.read(args);
  if (m.size() == 1) return m(0, 0);
  if (m.size() == 2) return m(axis);
  throw ParameterError(
      param.name, "must be one number or [x, y], got " + std::to_string(m.size()) + " values",
      "write `" + param.name + " = 2700.0` or `" + param.name + " = [2700.0, 2800.0]`");
}
}  // namespace

BlockDescription XyStage::description() {
  return BlockDescription{
      "plant.xy_stage",
      "Parallel-kinematics XY stage of Eq. (3.9): two second-order axes with cross-coupling."}
      .input("ux", 1, "V", "x drive: volts, or a hysteresis block's output", /*feedthrough=*/false)
      .input("uy", 1, "V", "y drive: volts, or a hysteresis block's output", /*feedthrough=*/false)
      .input("wx", 1, "m", "added to x's excitation: a coupling operator's output or a disturbance",
             /*feedthrough=*/false)
      .input("wy", 1, "m", "added to y's excitation: a coupling operator's output or a disturbance",
             /*feedthrough=*/false)
      .output("x", 1, "m", "position x")
      .output("y", 1, "m", "position y")
      .output("dx", 1, "m/s", "velocity ẋ")
      .output("dy", 1, "m/s", "velocity ẏ")
      .param(kWn)
      .param(kZeta)
      .param(kGain)
      .param(kCoupling)
      .param(kX0)
      .param(kY0);
}

XyStage::XyStage(const BlockArgs& args) : Block(args), x0_(kX0.read(args)), y0_(kY0.read(args)) {
  const std::vector<double>& coupling = kCoupling.read(args);
  for (int i = 0; i < 2; ++i) {
    const double wn = per_axis(kWn, args, i);
    axes_[static_cast<std::size_t>(i)] =
        Axis{wn * wn, 2.0 * per_axis(kZeta, args, i) * wn, per_axis(kGain, args, i),
             coupling[static_cast<std::size_t>(i)]};
  }
  declare_continuous_state(4);
  set_sample_time(SampleTime::continuous());
}

void XyStage::initialize(double* x0) {
  x0[0] = x0_;
  x0[1] = 0.0;
  x0[2] = y0_;
  x0[3] = 0.0;
}

void XyStage::output(const Context& ctx) const {
  const double* q = state(ctx);
  out(0)[0] = q[0];
  out(1)[0] = q[2];
  out(2)[0] = q[1];
  out(3)[0] = q[3];
}

void XyStage::derivatives(const Context& ctx, double* dxdt) const {
  const double* q = state(ctx);
  const Axis& ax = axes_[0];
  const Axis& ay = axes_[1];
  // Eq. (3.9) solved for ẍ and ÿ.
  dxdt[0] = q[1];
  dxdt[1] = ax.wn2 * (ax.gain * in(kUx)[0] + ax.coupling * q[2] + in(kWx)[0] - q[0]) -
            ax.two_zeta_wn * q[1];
  dxdt[2] = q[3];
  dxdt[3] = ay.wn2 * (ay.gain * in(kUy)[0] + ay.coupling * q[0] + in(kWy)[0] - q[2]) -
            ay.two_zeta_wn * q[3];
}

bool XyStage::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  // Eq. (3.9) in state form, state (x, ẋ, y, ẏ), inputs (ux, uy, wx, wy).
  const Axis& ax = axes_[0];
  const Axis& ay = axes_[1];
  a->setZero(4, 4);
  (*a)(0, 1) = 1.0;
  (*a)(1, 0) = -ax.wn2;
  (*a)(1, 1) = -ax.two_zeta_wn;
  (*a)(1, 2) = ax.wn2 * ax.coupling;
  (*a)(2, 3) = 1.0;
  (*a)(3, 2) = -ay.wn2;
  (*a)(3, 3) = -ay.two_zeta_wn;
  (*a)(3, 0) = ay.wn2 * ay.coupling;
  b->setZero(4, 4);
  (*b)(1, kUx) = ax.wn2 * ax.gain;
  (*b)(3, kUy) = ay.wn2 * ay.gain;
  (*b)(1, kWx) = ax.wn2;
  (*b)(3, kWy) = ay.wn2;
  return true;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::XyStage);
