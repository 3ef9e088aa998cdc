// `piezosim frequency-response FILE --block NAME [--from F0 --to F1 --points N | --at F1,F2,…]
//                              [-o OUT.h5] [--set block.param=value]...`
//
// G(jω) = C (jωI − A)⁻¹ B + D (Eq. 6.18) of a block that declares linear dynamics, A and B as
// it declares them, C and D probed from its outputs (framework/linear_model.hpp), for every
// input → output channel. Prints frequency (Hz), magnitude, dB and phase (deg); writes the
// arrays with -o (output/frequency_response_file.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/diagram.hpp"
#include "framework/error.hpp"
#include "framework/linear_model.hpp"
#include "framework/registry.hpp"
#include "framework/scenario.hpp"
#include "output/frequency_response_file.hpp"

namespace piezosim::cli {

namespace {

struct Options {
  std::string file;
  std::string block;
  std::optional<double> from, to;
  int points = 200;
  std::vector<double> at;
  std::string output;
  std::vector<std::string> overrides;
};

/// The options of `piezosim frequency-response`, declared into `o`.
std::unique_ptr<CLI::App> frequency_response_command_line(Options& o) {
  auto app = make_command(
      "frequency-response",
      "G(jω) = C(jωI − A)⁻¹B + D of a linear block (plant.state_space, second_order,\n"
      "transfer_function, rod, …) for each input → output pair: frequency (Hz), magnitude, dB,\n"
      "phase (deg, unwrapped along frequency).");
  app->add_option("FILE", o.file, "the scenario (.toml)")->required();
  app->add_option("--block", o.block, "the block of the scenario")->required()->type_name("NAME");
  auto* from = app->add_option("--from", o.from,
                               "a logarithmic sweep from F0 to F1 Hz (default: two decades\n"
                               "around the block's natural frequencies)")
                   ->check(positive_finite())
                   ->type_name("F0");
  auto* to = app->add_option("--to", o.to, "the sweep's upper end (Hz)")
                 ->check(positive_finite())
                 ->type_name("F1");
  from->needs(to);
  to->needs(from);
  app->add_option("--points", o.points, "points of the sweep")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str()
      ->type_name("N");
  app->add_option("--at", o.at, "these frequencies (Hz) instead of a sweep")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(positive_finite())
      ->excludes(from)
      ->excludes(to)
      ->type_name("F1,F2,…");
  app->add_option("-o,--output", o.output,
                  "write /frequency_response/<block>/{frequency,magnitude,phase}")
      ->type_name("OUT.h5");
  add_set_option(*app, o.overrides)->description("override a parameter first");
  return app;
}

/// Two decades around the model's natural frequencies (1 Hz … 1 kHz for a model without).
std::pair<double, double> default_range(const LinearModel& m) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(m.a, false);
  double lo = 0, hi = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const double f = std::abs(es.eigenvalues()(i)) / (2 * std::numbers::pi);
    if (!(f > 0)) continue;
    lo = lo > 0 ? std::min(lo, f) : f;
    hi = std::max(hi, f);
  }
  if (!(lo > 0)) return {1.0, 1e3};
  return {lo / 10, hi * 10};
}

std::vector<std::string> channel_names(const std::vector<std::string>& ports,
                                       const std::vector<int>& widths) {
  std::vector<std::string> v;
  for (std::size_t p = 0; p < ports.size(); ++p) {
    for (int k = 0; k < widths[p]; ++k) {
      v.push_back(widths[p] == 1 ? ports[p] : ports[p] + "[" + std::to_string(k) + "]");
    }
  }
  return v;
}

}  // namespace

int command_frequency_response(const std::vector<std::string>& args) {
  Options o;
  const auto app = frequency_response_command_line(o);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (o.from && !(*o.from < *o.to)) return usage_error(*app, "--from must be below --to");
  try {
    const Scenario sc = load_scenario(o.file, o.overrides);
    auto diagram = Diagram::build(sc);
    const int v = diagram->find(o.block);
    if (v < 0) {
      std::vector<std::string> names;
      names.reserve(static_cast<std::size_t>(diagram->size()));
      for (int i = 0; i < diagram->size(); ++i) names.push_back(diagram->block(i).name());
      const std::string near = nearest_name(o.block, names);
      return usage_error(*app,
                         "the scenario has no block '" + o.block + "'" +
                             (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
    Block& block = diagram->block(v);
    const std::optional<LinearModel> model = linear_model(block);
    if (!model) {
      return usage_error(*app, "block '" + o.block + "' (" + block.type() +
                                   ") declares no linear dynamics; name a linear plant");
    }
    std::vector<double> freqs = o.at;
    if (freqs.empty()) {
      const auto [f0, f1] = o.from ? std::pair{*o.from, *o.to} : default_range(*model);
      freqs.resize(static_cast<std::size_t>(o.points));
      for (int k = 0; k < o.points; ++k) {
        const double s = static_cast<double>(k) / static_cast<double>(o.points - 1);
        freqs[static_cast<std::size_t>(k)] = f0 * std::pow(f1 / f0, s);
      }
    }
    FrequencyResponseTable t;
    t.block = o.block;
    t.frequency = freqs;
    std::vector<std::string> in_ports, out_ports;
    std::vector<int> in_widths, out_widths;
    for (const auto& p : block.inputs()) {
      in_ports.push_back(p.name);
      in_widths.push_back(p.width);
    }
    for (const auto& p : block.outputs()) {
      out_ports.push_back(p.name);
      out_widths.push_back(p.width);
    }
    t.inputs = channel_names(in_ports, in_widths);
    t.outputs = channel_names(out_ports, out_widths);
    const std::size_t np = t.outputs.size();
    const std::size_t nm = t.inputs.size();
    t.magnitude.resize(freqs.size() * np * nm);
    t.phase.resize(freqs.size() * np * nm);
    for (std::size_t k = 0; k < freqs.size(); ++k) {
      const Eigen::MatrixXcd g = model->transfer(2 * std::numbers::pi * freqs[k]);
      for (std::size_t i = 0; i < np; ++i) {
        for (std::size_t j = 0; j < nm; ++j) {
          const std::size_t at = (k * np + i) * nm + j;
          const auto gij = g(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
          t.magnitude[at] = std::abs(gij);
          double ph = std::arg(gij) * 180 / std::numbers::pi;
          if (k > 0) {  // unwrapped: the nearest branch to the previous frequency's phase
            const double prev = t.phase[at - np * nm];
            ph += 360 * std::round((prev - ph) / 360);
          }
          t.phase[at] = ph;
        }
      }
    }
    for (std::size_t i = 0; i < np; ++i) {
      for (std::size_t j = 0; j < nm; ++j) {
        std::printf("%s: %s -> %s\n%16s %16s %12s %12s\n", o.block.c_str(), t.inputs[j].c_str(),
                    t.outputs[i].c_str(), "frequency_Hz", "magnitude", "dB", "phase_deg");
        for (std::size_t k = 0; k < freqs.size(); ++k) {
          const std::size_t at = (k * np + i) * nm + j;
          std::printf("%16.9g %16.9g %12.6g %12.6g\n", freqs[k], t.magnitude[at],
                      20 * std::log10(t.magnitude[at]), t.phase[at]);
        }
      }
    }
    if (!o.output.empty()) {
      try {
        write_frequency_response(o.output, sc.text_as_run, t);
      } catch (const Error& e) {
        std::cerr << "piezosim: error: cannot write '" << o.output << "': " << e.what()
                  << "\n  hint: check that the folder exists and is writable\n";
        return kExitUser;
      }
    }
    return kExitOk;
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
}

}  // namespace piezosim::cli
