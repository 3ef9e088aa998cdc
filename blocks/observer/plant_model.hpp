// The plant model of a model-based block (control.state_tracking, observer.luenberger,
// observer.kalman): the matrices A, B, C given as parameters, or the declared dynamics of a
// named linear block of the scenario (`model = "rod"`), read once at build time
// (ResolvesBlocks::resolve, framework/linear_model.hpp).
#pragma once

#include <string>

#include "framework/linear_model.hpp"
#include "framework/parameter_handle.hpp"

namespace piezosim::blocks::plant_model {

inline const MatrixParam kA = Param::matrix("A", "1/s", "model state matrix, n×n (or `model`)");
inline const MatrixParam kB =
    Param::matrix("B", "", "model input matrix, n×1 (a row of n values is read as a column)");
inline const MatrixParam kC = Param::matrix("C", "", "model output matrix, p×n");
inline const StringParam kModel =
    Param::string("model",
                  "a linear block of this scenario whose dynamics are the model, "
                  "instead of A, B, C (e.g. \"rod\")")
        .defaults_to(std::string());
inline const StringParam kModelOutput =
    Param::string("model_output",
                  "with `model`: its output that is the measured y "
                  "(default: its first output)")
        .defaults_to(std::string());

/// Reads the parameters: either all of A, B, C or `model`.
class PlantModel {
 public:
  explicit PlantModel(const BlockArgs& args);
  /// Whether the model comes from a block (known at resolve()) rather than from A, B, C.
  bool from_block() const { return !block_.empty(); }
  /// The model given as matrices (not from_block()).
  const LinearModel& matrices() const { return given_; }
  /// The model: the matrices, or the named block's (its `model_output` rows).
  LinearModel resolve(const BlockLookup& blocks) const;

 private:
  std::string block_;
  std::string output_;
  LinearModel given_;
};

}  // namespace piezosim::blocks::plant_model
