#include "framework/identify/fit_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/error.hpp"
#include "framework/log_sink.hpp"
#include "framework/scenario.hpp"

namespace piezosim::identify {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A time or tolerance as TOML: 17 significant digits, so that the text reads back the double.
std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// A TOML basic string: the path with backslashes and quotes escaped.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Keeps the two logged signals of a residual run in memory.
class ResidualSink final : public LogSink {
 public:
  ResidualSink(double from, double to) : from_(from), to_(to) {}
  int add_time_axis(const std::string& /*name*/) override { return axes_++; }
  int add_signal(const LoggedSignal& signal) override {
    if (signal.block == "measured") measured_ = signals_;
    if (signal.block == "model") model_ = signals_;
    return signals_++;
  }
  void begin() override {}
  void append_axis_row(int /*axis*/, double t, const double* const* values) override {
    // Both signals are continuous and logged on the one "step" axis: values[k] is signal k.
    if (t < from_ || t > to_ || measured_ < 0 || model_ < 0) return;
    residuals.push_back(values[measured_][0] - values[model_][0]);
  }
  void flush_if_full() override {}
  void flush() override {}
  void close(const std::map<std::string, MetaValue>& /*meta*/,
             const std::vector<MetricValue>& /*metrics*/) override {}

  std::vector<double> residuals;

 private:
  double from_;
  double to_;
  int axes_ = 0;
  int signals_ = 0;
  int measured_ = -1;
  int model_ = -1;
};

}  // namespace

FitScenario::FitScenario(const LoggedPair& pair, const std::string& model_type,
                         const Parameters& model, double from, double to, bool hold_input,
                         double rtol)
    : start_(model), from_(from), to_(to) {
  const std::size_t n = samples_in_window(pair, from, to);
  if (n < 2) {
    throw UserError(SourceLocation{pair.file, 0, 0},
                    "the window [" + exact(from) + ", " + exact(to) + "] s holds " +
                        std::to_string(n) + " samples; a fit needs more",
                    "widen --from/--to to the part of the record with the response in it");
  }
  for (const double v : pair.y) y_scale_ = std::max(y_scale_, std::abs(v));
  // The residual rows: the sample times, as a [log] period (a "step" axis would follow the
  // solver's steps, which differ between parameter values).
  const double dt = (pair.t.back() - pair.t.front()) / static_cast<double>(pair.t.size() - 1);
  for (std::size_t k = 1; k < pair.t.size(); ++k) {
    if (std::abs(pair.t[k] - pair.t[k - 1] - dt) > 1e-6 * dt) {
      throw UserError(
          SourceLocation{pair.file, 0, 0},
          "the time axis of " + pair.input + " is not uniform (row " + std::to_string(k) + ")",
          "log the pair with a [log] period, or resample it to uniform steps");
    }
  }
  const double atol = rtol * (y_scale_ > 0.0 ? y_scale_ : 1.0);
  const std::string file = std::filesystem::absolute(pair.file).string();
  text_ = "[simulation]\nt_end = " + exact(to) +
          "\n\n[solver]\nmethod = \"erk\"\nrtol = " + exact(rtol) + "\natol = " + exact(atol) +
          "\n\n";
  text_ += "[[block]]\nname = \"u\"\ntype = \"trajectory.from_file\"\nfile = " + toml_string(file) +
           "\ndataset = " + toml_string(pair.input) +
           (hold_input ? "\ninterpolation = \"hold\"\n\n" : "\n\n");
  text_ += "[[block]]\nname = \"measured\"\ntype = \"trajectory.from_file\"\nfile = " +
           toml_string(file) + "\ndataset = " + toml_string(pair.output) + "\n\n";
  if (hold_input) {
    // A held input is a discrete signal: through a sample-and-hold on the record's grid the
    // engine sees it held between instants and advances a linear model exactly (no solver).
    text_ += "[[block]]\nname = \"held\"\ntype = \"daq.sample_hold\"\nperiod = " + exact(dt) +
             "\noffset = " + exact(pair.t.front()) + "\n\n";
  }
  text_ += "[[block]]\nname = \"model\"\ntype = " + toml_string(model_type) + "\n";
  for (const auto& [name, value] : model.all()) {
    text_ += name + " = " + to_toml_text(value.first) + "\n";
  }
  text_ +=
      "\n[[block]]\nname = \"err\"\ntype = \"metrics.tracking_error\"\nt_from = " + exact(from) +
      "\nt_to = " + exact(to) + "\n\n";
  text_ += std::string("[connections]\n") +
           (hold_input ? "held.u = \"u.y\"\nmodel.u = \"held.y\"\n" : "model.u = \"u.y\"\n") +
           "err.r = \"measured.y\"\nerr.y = \"model.y\"\n\n"
           "[log]\nsignals = [\"measured.y\", \"model.y\"]\nperiod = " +
           exact(dt) + "\n";
  scenario_ = std::make_unique<Scenario>(parse_scenario(text_, "identify-fit.toml"));
  diagram_ = Diagram::build(*scenario_);
  model_index_ = diagram_->find("model");
}

FitScenario::~FitScenario() = default;

bool FitScenario::set_model(const std::vector<std::pair<std::string, ParamValue>>& values) {
  BlockEntry& entry = scenario_->blocks[static_cast<std::size_t>(model_index_)];
  entry.params = start_;
  for (const auto& [name, value] : values) entry.params.set(name, value);
  try {
    return diagram_->replace_block(model_index_, entry);
  } catch (const std::exception&) {
    return false;  // a value the block rejects (e.g. a negative ζ): no model there
  }
}

double FitScenario::rms_error(const std::vector<std::pair<std::string, ParamValue>>& values) {
  ++runs_;
  if (!set_model(values)) return kInf;
  try {
    Simulator sim(*diagram_, *scenario_);
    sim.set_log_only_outputs(false);
    const RunResult r = sim.run(nullptr);
    if (r.status != RunResult::Status::kCompleted) return kInf;
    for (const MetricValue& m : r.metrics) {
      if (m.block != "err" || m.name != "rms_error") continue;
      if (!std::isfinite(m.value)) return kInf;
      return m.value;
    }
  } catch (const std::exception&) {
  }
  return kInf;
}

std::vector<double> FitScenario::residuals(
    const std::vector<std::pair<std::string, ParamValue>>& values) {
  ++runs_;
  if (!set_model(values)) return {};
  try {
    Simulator sim(*diagram_, *scenario_);
    ResidualSink sink(from_, to_);
    const RunResult r = sim.run(&sink);
    if (r.status != RunResult::Status::kCompleted) return {};
    for (const double e : sink.residuals) {
      if (!std::isfinite(e)) return {};
    }
    return sink.residuals;
  } catch (const std::exception&) {
    return {};
  }
}

}  // namespace piezosim::identify
