#include "framework/linear_model.hpp"

#include <algorithm>

#include "framework/error.hpp"
#include "framework/registry.hpp"

namespace piezosim {

LinearModel LinearModel::output_port(int port, int width) const {
  LinearModel m;
  const auto first = static_cast<Eigen::Index>(output_offsets[static_cast<std::size_t>(port)]);
  m.a = a;
  m.b = b;
  m.c = c.middleRows(first, width);
  m.d = d.middleRows(first, width);
  m.input_offsets = input_offsets;
  m.output_offsets = {0};
  return m;
}

Eigen::MatrixXcd LinearModel::transfer(double omega) const {
  using Complex = std::complex<double>;
  Eigen::MatrixXcd m = -a.cast<Complex>();
  m.diagonal().array() += Complex(0.0, omega);
  const Eigen::MatrixXcd x = m.partialPivLu().solve(b.cast<Complex>());
  return c.cast<Complex>() * x + d.cast<Complex>();
}

namespace {

/// Points the block's ports at local buffers for the probe and puts them back afterwards.
class PortProbe {
 public:
  explicit PortProbe(Block& block) : block_(block) {
    for (const auto& in : block.inputs()) {
      saved_inputs_.push_back(in.data);
      input_offsets_.push_back(inputs_);
      inputs_ += in.width;
    }
    for (const auto& out : block.outputs()) {
      saved_outputs_.push_back(out.data);
      saved_needed_.push_back(out.needed);
      output_offsets_.push_back(outputs_);
      outputs_ += out.width;
    }
    u_.assign(static_cast<std::size_t>(inputs_), 0.0);
    y_.assign(static_cast<std::size_t>(outputs_), 0.0);
    auto& ins = block.mutable_inputs();
    for (std::size_t p = 0; p < ins.size(); ++p) {
      ins[p].data = u_.data() + input_offsets_[p];
    }
    auto& outs = block.mutable_outputs();
    for (std::size_t p = 0; p < outs.size(); ++p) {
      outs[p].data = y_.data() + output_offsets_[p];
      outs[p].needed = true;
    }
    x_.assign(static_cast<std::size_t>(block.state_offset()) +
                  static_cast<std::size_t>(block.continuous_state_size()),
              0.0);
  }
  ~PortProbe() {
    auto& ins = block_.mutable_inputs();
    for (std::size_t p = 0; p < ins.size(); ++p) ins[p].data = saved_inputs_[p];
    auto& outs = block_.mutable_outputs();
    for (std::size_t p = 0; p < outs.size(); ++p) {
      outs[p].data = saved_outputs_[p];
      outs[p].needed = saved_needed_[p];
    }
  }
  PortProbe(const PortProbe&) = delete;
  PortProbe& operator=(const PortProbe&) = delete;

  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  const std::vector<int>& input_offsets() const { return input_offsets_; }
  const std::vector<int>& output_offsets() const { return output_offsets_; }
  double* state() { return x_.data() + block_.state_offset(); }
  std::vector<double>& u() { return u_; }

  /// The outputs at the present state and inputs (t = 0, a trial evaluation: no memory moves).
  Eigen::VectorXd evaluate() {
    Context ctx;
    ctx.x = x_.data();
    ctx.major = false;
    block_.output(ctx);
    return Eigen::Map<const Eigen::VectorXd>(y_.data(), outputs_);
  }

 private:
  Block& block_;
  std::vector<const double*> saved_inputs_;
  std::vector<double*> saved_outputs_;
  std::vector<bool> saved_needed_;
  std::vector<int> input_offsets_;
  std::vector<int> output_offsets_;
  int inputs_ = 0;
  int outputs_ = 0;
  std::vector<double> u_, y_, x_;
};

}  // namespace

std::optional<LinearModel> linear_model(Block& block) {
  LinearModel m;
  if (!block.linear_dynamics(&m.a, &m.b)) return std::nullopt;
  const Eigen::Index n = m.a.rows();
  PortProbe probe(block);
  m.input_offsets = probe.input_offsets();
  m.output_offsets = probe.output_offsets();
  const Eigen::VectorXd y0 = probe.evaluate();  // an affine part (none in a linear block)
  m.c.resize(probe.outputs(), n);
  double* x = probe.state();
  for (Eigen::Index j = 0; j < n; ++j) {
    x[j] = 1.0;
    m.c.col(j) = probe.evaluate() - y0;
    x[j] = 0.0;
  }
  m.d = Eigen::MatrixXd::Zero(probe.outputs(), probe.inputs());
  const auto& ins = block.inputs();
  for (std::size_t p = 0; p < ins.size(); ++p) {
    if (!ins[p].feedthrough) continue;  // by declaration, y does not read this input
    for (int k = 0; k < ins[p].width; ++k) {
      const auto j = static_cast<std::size_t>(m.input_offsets[p]) + static_cast<std::size_t>(k);
      probe.u()[j] = 1.0;
      m.d.col(static_cast<Eigen::Index>(j)) = probe.evaluate() - y0;
      probe.u()[j] = 0.0;
    }
  }
  return m;
}

LinearModel model_of_named_block(const BlockLookup& blocks, const std::string& param,
                                 const std::string& name, const std::string& output) {
  Block* b = blocks.find(name);
  if (b == nullptr) {
    const std::string near = nearest_name(name, blocks.names());
    throw ParameterError(param, "names no block '" + name + "'",
                         near.empty() ? "give the name of a linear block of this scenario"
                                      : "did you mean '" + near + "'?");
  }
  std::optional<LinearModel> m = linear_model(*b);
  if (!m) {
    throw ParameterError(
        param, "names block '" + name + "' (" + b->type() + "), which declares no linear dynamics",
        "name a linear plant (plant.state_space, plant.second_order, "
        "plant.transfer_function, plant.rod, …) or give A, B and C");
  }
  int port = 0;
  if (!output.empty()) {
    port = b->find_output(output);
    if (port < 0) {
      throw ParameterError(param + "_output",
                           "names no output '" + output + "' of block '" + name + "'",
                           "`piezosim describe " + b->type() + "` lists its outputs");
    }
  }
  if (b->outputs().empty()) {
    throw ParameterError(param, "names block '" + name + "', which has no outputs");
  }
  return m->output_port(port, b->outputs()[static_cast<std::size_t>(port)].width);
}

}  // namespace piezosim
