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
#include <numbers>
#include <optional>
#include <string>
#include <vector>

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

const char* kFrequencyResponseUsage =
    "usage: piezosim frequency-response FILE --block NAME\n"
    "           [--from F0 --to F1 [--points N] | --at F1,F2,…] [-o OUT.h5] [--set k=v]...\n"
    "\n"
    "G(jω) = C(jωI − A)⁻¹B + D of a linear block (plant.state_space, second_order,\n"
    "transfer_function, rod, …) for each input → output pair: frequency (Hz), magnitude, dB,\n"
    "phase (deg, unwrapped along frequency).\n"
    "\n"
    "  --block NAME        the block of the scenario\n"
    "  --from F0 --to F1   a logarithmic sweep from F0 to F1 Hz (default: two decades around the\n"
    "                      block's natural frequencies)\n"
    "  --points N          points of the sweep (default 200)\n"
    "  --at F1,F2,…        these frequencies (Hz) instead of a sweep\n"
    "  -o, --output OUT    write /frequency_response/<block>/{frequency,magnitude,phase}\n"
    "  --set k=v           override a parameter first\n"
    "\n"
    "exit status: 0 ok, 2 user error\n";

struct Options {
  std::string file;
  std::string block;
  std::optional<double> from, to;
  long points = 200;
  std::vector<double> at;
  std::string output;
  std::vector<std::string> overrides;
};

[[noreturn]] void fail_usage(const std::string& what) {
  std::cerr << "piezosim frequency-response: error: " << what
            << "\n  hint: run `piezosim frequency-response --help`\n";
  std::exit(kExitUser);
}

double parse_hz(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v > 0) || !std::isfinite(v)) {
    fail_usage(flag + " expects a frequency in Hz > 0, got '" + text + "'");
  }
  return v;
}

Options parse(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) fail_usage(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kFrequencyResponseUsage;
      std::exit(kExitOk);
    } else if (a == "--block") {
      o.block = value();
    } else if (a == "--from") {
      o.from = parse_hz(a, value());
    } else if (a == "--to") {
      o.to = parse_hz(a, value());
    } else if (a == "--points") {
      const std::string& v = value();
      std::size_t used = 0;
      try {
        o.points = std::stol(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || o.points < 2) fail_usage("--points expects an integer >= 2");
    } else if (a == "--at") {
      const std::string& v = value();
      std::size_t start = 0;
      while (start <= v.size()) {
        const std::size_t comma = std::min(v.find(',', start), v.size());
        o.at.push_back(parse_hz("--at", v.substr(start, comma - start)));
        start = comma + 1;
      }
    } else if (a == "-o" || a == "--output") {
      o.output = value();
    } else if (a == "--set") {
      o.overrides.push_back(value());
    } else if (!a.empty() && a[0] == '-') {
      fail_usage("unknown option '" + a + "'");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      fail_usage("unexpected argument '" + a + "'");
    }
  }
  if (o.file.empty()) fail_usage("needs a scenario FILE");
  if (o.block.empty()) fail_usage("needs --block NAME");
  if (!o.at.empty() && (o.from || o.to)) fail_usage("give either --at or --from/--to");
  if (o.from.has_value() != o.to.has_value()) fail_usage("--from and --to go together");
  if (o.from && !(*o.from < *o.to)) fail_usage("--from must be below --to");
  return o;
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
  const Options o = parse(args);
  try {
    const Scenario sc = load_scenario(o.file, o.overrides);
    auto diagram = Diagram::build(sc);
    const int v = diagram->find(o.block);
    if (v < 0) {
      std::vector<std::string> names;
      names.reserve(static_cast<std::size_t>(diagram->size()));
      for (int i = 0; i < diagram->size(); ++i) names.push_back(diagram->block(i).name());
      const std::string near = nearest_name(o.block, names);
      fail_usage("the scenario has no block '" + o.block + "'" +
                 (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
    Block& block = diagram->block(v);
    const std::optional<LinearModel> model = linear_model(block);
    if (!model) {
      fail_usage("block '" + o.block + "' (" + block.type() +
                 ") declares no linear dynamics; name a linear plant");
    }
    std::vector<double> freqs = o.at;
    if (freqs.empty()) {
      const auto [f0, f1] = o.from ? std::pair{*o.from, *o.to} : default_range(*model);
      freqs.resize(static_cast<std::size_t>(o.points));
      for (long k = 0; k < o.points; ++k) {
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
