// A block's linear time-invariant model read at build time: dx/dt = A x + B u, y = C x + D u,
// with u the block's inputs and y its outputs concatenated in port order.
//
// A and B are what the block declares (Block::linear_dynamics). C and D are probed: the
// outputs of a linear block are linear in its state and inputs, so output() evaluated at the
// unit vectors (minus its value at zero) gives C's columns, and D's for the inputs with direct
// feedthrough (the others do not reach the outputs by declaration). Blocks therefore need not
// declare an output map of their own. Used by control.state_tracking and the observers
// (`model = "<block>"`) and by `piezosim frequency-response`.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "framework/block.hpp"

namespace piezosim {

/// Other blocks of the diagram, by name: what ResolvesBlocks::resolve() receives.
class BlockLookup {
 public:
  virtual ~BlockLookup() = default;
  /// The block named `name`, or nullptr.
  virtual Block* find(const std::string& name) const = 0;
  /// Every block's name, for "did you mean" hints.
  virtual std::vector<std::string> names() const = 0;
};

/// A block configured from another block of the diagram (an observer's `model = "rod"`) also
/// derives from this. The diagram calls resolve() once, after every block is created and
/// connected and before widths are inferred, so that the block can still declare its widths
/// and state size from what it found. A mixin rather than a virtual of Block: the block API
/// stays as it is for every other block. Throws ParameterError.
class ResolvesBlocks {
 public:
  virtual ~ResolvesBlocks() = default;
  virtual void resolve(const BlockLookup& blocks) = 0;
};

struct LinearModel {
  Eigen::MatrixXd a;                ///< n×n
  Eigen::MatrixXd b;                ///< n×m
  Eigen::MatrixXd c;                ///< p×n
  Eigen::MatrixXd d;                ///< p×m
  std::vector<int> input_offsets;   ///< per input port: its first column of B and D
  std::vector<int> output_offsets;  ///< per output port: its first row of C and D

  /// The rows of C and D of one output port.
  LinearModel output_port(int port, int width) const;
  /// G(jω) = C (jωI − A)⁻¹ B + D (Eq. 6.18), p×m, at ω rad/s.
  Eigen::MatrixXcd transfer(double omega) const;
};

/// The model of `block`, or nullopt when it declares no linear dynamics. Every port width must
/// be known (fixed by the block's parameters, or inferred already). Leaves the block's port
/// bindings as they were.
std::optional<LinearModel> linear_model(Block& block);

/// The linear model of the block named by parameter `param` (its value `name`), for a block's
/// resolve(): the rows of output port `output` ("" = the first output). @throws ParameterError
/// naming `param` when there is no such block, it is not linear, or has no such output.
LinearModel model_of_named_block(const BlockLookup& blocks, const std::string& param,
                                 const std::string& name, const std::string& output = {});

}  // namespace piezosim
