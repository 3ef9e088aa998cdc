// The fit scenario of `piezosim identify second_order | transfer_function` (issue 17): the
// logged input replayed into a model block, compared with the logged output.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "framework/identify/logged_pair.hpp"
#include "framework/parameter.hpp"

namespace piezosim {
class Diagram;
struct Scenario;
}  // namespace piezosim

namespace piezosim::identify {

/// Built in memory from the pair, once:
///   u        trajectory.from_file of the input dataset (its own time axis), linear between
///            the samples, or held (`hold_input`: the input of a rig's DAC, a zero-order hold;
///            then through `held`, a daq.sample_hold on the record's grid, so that a linear
///            model is advanced exactly, without the solver)
///   measured trajectory.from_file of the output dataset
///   model    the block being fitted, model.u = u.y
///   err      metrics.tracking_error, r = measured.y, y = model.y, over [from, to]
/// with t_end = to. An evaluation sets the model's parameters on the kept scenario entry and
/// re-creates that one block (Diagram::replace_block, the reuse path of the sweep's RunWorker:
/// no parse, no graph), then runs a new Simulator on the kept diagram.
class FitScenario {
 public:
  /// `model` holds the model block's start parameters (all those the fit varies, and any fixed
  /// ones). `rtol` is the solver's relative tolerance; the absolute one is rtol·max|y|.
  /// @throws UserError when the window holds fewer than two samples, the time axis is not
  /// uniform, or the scenario is invalid.
  FitScenario(const LoggedPair& pair, const std::string& model_type, const Parameters& model,
              double from, double to, bool hold_input = false, double rtol = 1e-9);
  ~FitScenario();
  FitScenario(const FitScenario&) = delete;
  FitScenario& operator=(const FitScenario&) = delete;

  /// err.rms_error of a run with `values` (name → value) set on the model; +inf when the block
  /// rejects them, the diagram cannot keep its structure, or the run fails. Never throws.
  double rms_error(const std::vector<std::pair<std::string, ParamValue>>& values);

  /// measured − model at the sample times in the window [from, to] (logged with the record's
  /// period, so every parameter value gives the same rows). Empty on a failure.
  std::vector<double> residuals(const std::vector<std::pair<std::string, ParamValue>>& values);

  /// The scenario text it was built from (for messages and tests).
  const std::string& text() const { return text_; }
  /// Runs made (evaluations of rms_error and residuals).
  std::size_t runs() const { return runs_; }
  /// The output's scale max|y| over the whole record.
  double output_scale() const { return y_scale_; }

 private:
  bool set_model(const std::vector<std::pair<std::string, ParamValue>>& values);

  std::string text_;
  std::unique_ptr<Scenario> scenario_;
  std::unique_ptr<Diagram> diagram_;
  int model_index_ = -1;
  Parameters start_;
  double from_ = 0.0;
  double to_ = 0.0;
  double y_scale_ = 0.0;
  std::size_t runs_ = 0;
};

}  // namespace piezosim::identify
