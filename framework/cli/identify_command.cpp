// `piezosim identify`: fits models to logged input/output data.
//
//   piezosim identify pi RUN.h5 --input /signals/u/y --output /signals/stage/y
//                     --thresholds 0,1,2,... [--modified] [--eta-search common|per-operator]
//                     [--eta LIST] [--offset] [--block-name NAME] [-o FILE.toml]
//   piezosim identify memory_polynomial RUN.h5 --input ... --output ... [--degree 3]
//                     [--block-name NAME] [-o FILE.toml]
//   piezosim identify second_order RUN.h5 --input ... --output ... [--from T0 --to T1]
//                     [--method local|global|NAME] [--max-evals N] [--block-name NAME] [-o F]
//   piezosim identify transfer_function RUN.h5 --input ... --output ... --order N [...]
//   piezosim identify beam --frequencies F1,F2,F3 [--shape POINTS.csv [--weight W]]
//                     [--model discontinuous|uniform] [--method NAME] [--max-evals N]
//
// The hysteresis fits (blocks/hysteresis/pi_identification.hpp, §2.2.4, §2.3.3) run on the
// logged samples as they are; the paper's error figures (e_max/x_max in %, the mean of |e|) and
// the RMS are printed as TOML comments, followed by a [[block]] ready to paste into a scenario
// (or written to -o FILE). The plant fits (framework/identify/plant_fit.hpp) run the model on the
// logged input through the optimiser layer and print the RMS residual and the conditioning.
// Options are declared with CLI11 (framework/cli/command_line.hpp).
// Exit status: 0 ok, 2 user error (options, file, dataset paths, lengths, thresholds, data
// that cannot be fitted), 3 an unexpected failure of the fit.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "blocks/hysteresis/pi_identification.hpp"
#include "framework/block_factory.hpp"
#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/error.hpp"
#include "framework/identify/beam_fit.hpp"
#include "framework/identify/logged_pair.hpp"
#include "framework/identify/plant_fit.hpp"
#include "output/logged_pair_file.hpp"

namespace piezosim::cli {

namespace {

/// A user error of this command: printed as `piezosim: error: what` + hint, exit 2.
struct IdentifyError {
  std::string what;
  std::string hint;
};

[[noreturn]] void user_error(std::string what, std::string hint = {}) {
  throw IdentifyError{std::move(what), std::move(hint)};
}

/// A number for the TOML block: 12 significant digits (finer than any fit is accurate), always
/// in a form TOML reads as a float ("2" becomes "2.0").
std::string num(double v) {
  if (v == 0.0) return "0.0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  std::string s(buf);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

/// `key = [v0, v1, …]` on lines of at most 95 characters, continuation lines aligned after
/// the bracket (TOML allows newlines inside an array).
std::string list_line(const std::string& key, const std::vector<double>& v) {
  const std::string head = key + " = [";
  const std::string indent(head.size(), ' ');
  std::string out = head;
  std::size_t column = head.size();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = num(v[i]) + (i + 1 < v.size() ? "," : "]");
    if (i > 0 && column + 1 + item.size() > 95) {
      out += "\n" + indent;
      column = indent.size();
    } else if (i > 0) {
      out += " ";
      ++column;
    }
    out += item;
    column += item.size();
  }
  if (v.empty()) out += "]";
  return out + "\n";
}

/// A number for the summary lines (6 significant digits).
std::string show(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double parse_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    user_error(what + ": '" + text + "' is not a finite number");
  }
  return v;
}

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  if (!text.empty() && text.back() == ',') {
    user_error(option + ": empty entry in '" + text + "'",
               "give numbers separated by commas, e.g. " + option + " 0,1,2,5,10");
  }
  std::string item;
  std::stringstream ss(text);
  while (std::getline(ss, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first == std::string::npos) {
      user_error(option + ": empty entry in '" + text + "'",
                 "give numbers separated by commas, e.g. " + option + " 0,1,2,5,10");
    }
    out.push_back(parse_number(item.substr(first, last - first + 1), option));
  }
  if (out.empty()) {
    user_error(option + " needs at least one number", "e.g. " + option + " 0,1,2,5,10");
  }
  return out;
}

std::vector<double> parse_thresholds(const std::string& text) {
  std::vector<double> r = parse_list(text, "--thresholds");
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] < 0.0) {
      user_error("--thresholds: threshold " + std::to_string(i) + " is " + show(r[i]) +
                     "; thresholds must be >= 0",
                 "the play thresholds r_i are input amplitudes (V), e.g. 0,1,2,5,10");
    }
    if (i > 0 && !(r[i] > r[i - 1])) {
      user_error("--thresholds: must be strictly increasing (" + show(r[i - 1]) +
                     " is followed by " + show(r[i]) + ")",
                 "sort them and remove duplicates");
    }
  }
  return r;
}

bool valid_block_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

struct Options {
  std::string model;
  std::string file;
  std::string input;
  std::string output;
  std::string out_file;
  std::string block_name;
  std::optional<std::string> thresholds;
  bool modified = false;
  std::optional<std::string> eta_search;
  std::optional<std::string> eta;
  bool offset = false;
  std::optional<std::string> degree;
  // second_order, transfer_function
  double from = 0.0;
  double to = 0.0;
  std::string method = "local";
  std::string interpolation = "linear";
  int max_evals = 600;
  int order = 2;
  // beam
  std::string frequencies;
  std::string beam_model = "discontinuous";
  std::string shape_file;
  double weight = identify::BeamMeasurement{}.weight;
  bool weight_given = false;
};

/// The words each model's options are bound to, and the options a model does not take but the
/// user may still give it (declared hidden, so that the error says which model they belong to).
struct Bound {
  std::string thresholds, eta_search, eta, degree;
  bool modified = false, offset = false;
  CLI::Option* thresholds_opt = nullptr;
  CLI::Option* eta_search_opt = nullptr;
  CLI::Option* eta_opt = nullptr;
  CLI::Option* degree_opt = nullptr;
  CLI::Option* modified_opt = nullptr;
  CLI::Option* offset_opt = nullptr;
  CLI::Option* to_opt = nullptr;
};

void add_common(CLI::App& sub, Options& o) {
  sub.add_option("RUN.h5", o.file, "the run file (or any HDF5 file with the two datasets)");
  sub.add_option("--input", o.input, "dataset of the input u, e.g. /signals/u/y")
      ->type_name("PATH");
  sub.add_option("--output", o.output, "dataset of the output y, e.g. /signals/stage/y")
      ->type_name("PATH");
  sub.add_option("--block-name", o.block_name, "name of the printed [[block]]")->type_name("NAME");
  sub.add_option("-o", o.out_file, "write the [[block]] to this file (the summary to stdout too)")
      ->type_name("FILE.toml");
  sub.footer("exit status: 0 ok, 2 user error, 3 run failure");
  sub.allow_extras();  // reported as "unknown option" below, as before CLI11
}

void add_pi_options(CLI::App& sub, Bound& b, bool visible) {
  const std::string group = visible ? "Options" : "";
  b.thresholds_opt = sub.add_option("--thresholds", b.thresholds,
                                    "the play thresholds r_i (V), strictly increasing")
                         ->type_name("R0,R1,...")
                         ->group(group);
  b.modified_opt = sub.add_flag("--modified", b.modified,
                                "the modified operator: also search the descending "
                                "factors eta")
                       ->group(group);
  b.eta_search_opt = sub.add_option("--eta-search", b.eta_search,
                                    "per-operator (default: one eta per operator, as Table 2.1) "
                                    "or common")
                         ->type_name("MODE")
                         ->group(group);
  b.eta_opt = sub.add_option("--eta", b.eta,
                             "the modified operator with fixed eta (one value, or one per "
                             "threshold; 0 is the paper's 'conventional' one-sided play)")
                  ->type_name("LIST")
                  ->group(group);
  b.offset_opt = sub.add_flag("--offset", b.offset,
                              "also fit a constant output offset (the paper's 'adjustable offset')")
                     ->group(group);
}

void add_degree_option(CLI::App& sub, Bound& b, bool visible) {
  b.degree_opt =
      sub.add_option("--degree", b.degree, "polynomial degree (default 3, Eq. (2.23)-(2.24))")
          ->type_name("N")
          ->group(visible ? "Options" : "");
}

void add_plant_options(CLI::App& sub, Options& o, Bound& b) {
  sub.add_option("--from", o.from, "start of the window the error is measured over")
      ->type_name("T0 (s)")
      ->check(CLI::NonNegativeNumber);
  b.to_opt = sub.add_option("--to", o.to, "end of the window (default: the end of the record)")
                 ->type_name("T1 (s)")
                 ->check(CLI::NonNegativeNumber);
  sub.add_option("--interpolation", o.interpolation,
                 "the input between samples: linear, or hold (a DAC's zero-order hold)")
      ->check(CLI::IsMember({"linear", "hold"}))
      ->capture_default_str();
  sub.add_option("--method", o.method,
                 "the optimiser: local (default), global, or an NLopt algorithm name")
      ->type_name("NAME");
  sub.add_option("--max-evals", o.max_evals, "runs of the model the optimiser may make")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str();
}

/// The checks of what CLI11 parsed that it cannot express (which model an option belongs to,
/// options that need each other), in the order the hand-written parser made them.
void check_options(Options& o, const Bound& b) {
  const bool pi = o.model == "pi";
  const auto given = [](const CLI::Option* opt) { return opt != nullptr && opt->count() > 0; };
  if (o.model == "memory_polynomial") {
    for (const CLI::Option* opt :
         {b.thresholds_opt, b.modified_opt, b.eta_search_opt, b.eta_opt, b.offset_opt}) {
      if (given(opt))
        user_error(opt->get_name() + " applies to 'identify pi' only",
                   "`piezosim identify --help`");
    }
    if (given(b.degree_opt)) o.degree = b.degree;
  }
  if (pi) {
    if (given(b.degree_opt)) user_error("--degree applies to 'identify memory_polynomial' only");
    if (given(b.thresholds_opt)) o.thresholds = b.thresholds;
    o.modified = b.modified;
    o.offset = b.offset;
    if (given(b.eta_search_opt)) o.eta_search = b.eta_search;
    if (given(b.eta_opt)) o.eta = b.eta;
  }
  if (o.file.empty()) user_error("identify " + o.model + " needs a run file RUN.h5");
  if (o.input.empty() || o.output.empty()) {
    user_error("identify " + o.model + " needs --input and --output (dataset paths)",
               "e.g. --input /signals/u/y --output /signals/stage/y");
  }
  if (pi && !o.thresholds) {
    user_error("identify pi needs --thresholds",
               "e.g. the 26 of Table 2.1: --thresholds "
               "0,1,2,3,4,5,6,7,8,9,10,12,14,16,18,20,22,24,26,28,30,35,40,45,50,55");
  }
  if (o.eta_search) {
    if (*o.eta_search != "common" && *o.eta_search != "per-operator") {
      user_error("--eta-search: '" + *o.eta_search + "' is not 'common' or 'per-operator'");
    }
    o.modified = true;  // a search implies the modified operator
  }
  if (o.eta && o.modified) {
    user_error(
        "--eta (fixed factors) and --modified / --eta-search (searched factors) exclude "
        "each other");
  }
  if (b.to_opt != nullptr && given(b.to_opt) && !(o.to > o.from)) {
    user_error("--to must be after --from (got " + show(o.from) + " and " + show(o.to) + ")");
  }
  if (o.block_name.empty()) {
    o.block_name = pi ? "pi" : (o.model == "memory_polynomial" ? "hysteresis" : "stage");
  }
  if (!valid_block_name(o.block_name)) {
    user_error("--block-name: '" + o.block_name + "' is not a block name",
               "use letters, digits and '_'");
  }
}

std::string source_line(const Options& o, std::size_t samples) {
  return "# piezosim identify " + o.model + ": " + o.file + ", input " + o.input + ", output " +
         o.output + ", " + std::to_string(samples) + " samples\n";
}

/// Writes the TOML either to -o FILE (the summary also to stdout) or to stdout.
int emit(const Options& o, const std::string& summary, const std::string& toml) {
  if (o.out_file.empty()) {
    std::cout << summary << toml;
    return kExitOk;
  }
  std::ofstream f(o.out_file);
  if (!f) user_error("cannot write '" + o.out_file + "'", "check that the folder exists");
  f << summary << toml;
  f.close();
  if (!f) user_error("cannot write '" + o.out_file + "'", "check the disk space");
  std::cout << summary << "# wrote " << o.out_file << "\n";
  return kExitOk;
}

std::string errors_line(const hysteresis::FitErrors& e) {
  return "# fit error: max " + show(e.max_percent) + " % of max |y| (max |e| = " + show(e.max_abs) +
         "), mean |e| = " + show(e.mean_abs) + ", RMS = " + show(e.rms) + " (output units)\n";
}

int identify_pi(const Options& o, const std::vector<double>& u, const std::vector<double>& y) {
  const std::vector<double> r = parse_thresholds(*o.thresholds);
  if (u.size() < r.size() + 2) {
    user_error("the record has " + std::to_string(u.size()) + " samples, too few for " +
                   std::to_string(r.size()) + " operators",
               "log more samples (a smaller [log] period) or use fewer thresholds");
  }
  const double u_min = *std::min_element(u.begin(), u.end());
  const double u_max = *std::max_element(u.begin(), u.end());
  if (!(u_max > u_min)) user_error("the input " + o.input + " is constant; nothing to identify");
  std::string notes;
  if (r.back() >= u_max - u_min) {
    notes += "# note: thresholds >= " + show(u_max - u_min) +
             " V (the input's span) are never released; their weights stay 0\n";
  }
  hysteresis::PiFit fit;
  std::string kind;
  std::string type;
  if (o.modified) {
    hysteresis::EtaSearchOptions opt;
    opt.fit_offset = o.offset;
    const bool common = o.eta_search && *o.eta_search == "common";
    fit = hysteresis::fit_modified_pi(
        u, y, r, common ? hysteresis::EtaSearch::kCommon : hysteresis::EtaSearch::kPerOperator,
        opt);
    kind = std::string("modified PI operator, eta searched (") +
           (common ? "common" : "per operator") + ")";
    type = "hysteresis.modified_pi";
  } else if (o.eta) {
    std::vector<double> eta = parse_list(*o.eta, "--eta");
    for (double e : eta) {
      if (e < 0.0) user_error("--eta: the factors must be >= 0 (got " + show(e) + ")");
    }
    if (eta.size() == 1) eta.assign(r.size(), eta.front());
    if (eta.size() != r.size()) {
      user_error("--eta has " + std::to_string(eta.size()) + " values for " +
                     std::to_string(r.size()) + " thresholds",
                 "give one common value or one per threshold");
    }
    fit = hysteresis::fit_pi_weights(u, y, r, eta, o.offset);
    kind = "modified PI operator, eta fixed";
    type = "hysteresis.modified_pi";
  } else {
    fit = hysteresis::fit_pi_weights(u, y, r, std::vector<double>(r.size(), 1.0), o.offset);
    kind = "classical PI operator (eta = 1)";
    type = "hysteresis.prandtl_ishlinskii";
  }
  for (double w : fit.weights) {
    if (!std::isfinite(w)) {
      std::cerr << "piezosim: identify failed: the weight fit produced a non-finite value\n";
      return kExitRun;
    }
  }
  int active = 0;
  for (double w : fit.weights) active += w > 0.0 ? 1 : 0;
  std::string summary = source_line(o, u.size());
  summary += "# " + kind + ", " + std::to_string(r.size()) + " thresholds, " +
             std::to_string(active) + " non-zero weights" +
             (o.offset ? ", offset " + show(fit.offset) : std::string()) + "\n";
  summary += errors_line(fit.errors);
  summary += notes;

  std::string toml = "[[block]]\nname = \"" + o.block_name + "\"\ntype = \"" + type + "\"\n";
  toml += list_line("thresholds", fit.thresholds);
  toml += list_line("weights", fit.weights);
  if (type == "hysteresis.modified_pi") toml += list_line("eta", fit.eta);
  if (o.offset) {
    const std::string& n = o.block_name;
    toml += "\n# The fitted offset is added to " + n +
            ".y by these two blocks; under\n"
            "# [connections] write:\n"
            "#   " +
            n + "_total.u1 = \"" + n +
            ".y\"\n"
            "#   " +
            n + "_total.u2 = \"" + n +
            "_offset.y\"\n"
            "[[block]]\nname = \"" +
            n + "_offset\"\ntype = \"trajectory.constant\"\nvalue = " + num(fit.offset) +
            "\n\n[[block]]\nname = \"" + n + "_total\"\ntype = \"math.sum\"\nsigns = \"++\"\n";
  }
  return emit(o, summary, toml);
}

/// Runs `block` (already constructed) along u and returns its output.
std::vector<double> simulate(Block& block, const std::vector<double>& u) {
  double in = 0.0, out = 0.0;
  auto& ins = block.mutable_inputs();
  auto& outs = block.mutable_outputs();
  ins[0].width = 1;
  ins[0].data = &in;
  outs[0].data = &out;
  block.finalize_widths();
  block.initialize(nullptr);
  std::vector<double> y;
  y.reserve(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    in = u[k];
    const Context ctx{static_cast<double>(k), nullptr, true};
    block.output(ctx);
    y.push_back(out);
    block.commit(ctx);
  }
  return y;
}

int identify_memory_polynomial(const Options& o, const std::vector<double>& u,
                               const std::vector<double>& y) {
  int degree = 3;
  if (o.degree) {
    const double d = parse_number(*o.degree, "--degree");
    if (d != std::floor(d) || d < 1 || d > 12) {
      user_error("--degree: must be a whole number from 1 to 12 (got " + *o.degree + ")");
    }
    degree = static_cast<int>(d);
  }
  std::size_t rising = 0, falling = 0, reversals = 0;
  int last = 0;
  for (std::size_t k = 1; k < u.size(); ++k) {
    const int m = u[k] > u[k - 1] ? 1 : (u[k] < u[k - 1] ? -1 : 0);
    rising += m > 0 ? 1 : 0;
    falling += m < 0 ? 1 : 0;
    if (m != 0 && last != 0 && m != last) ++reversals;
    if (m != 0) last = m;
  }
  const auto need = static_cast<std::size_t>(degree) + 1;
  if (rising < need || falling < need) {
    user_error("the input " + o.input + " has " + std::to_string(rising) + " rising and " +
                   std::to_string(falling) + " falling samples; a degree-" +
                   std::to_string(degree) + " fit needs at least " + std::to_string(need) +
                   " of each",
               "log a major loop: the input from its minimum to its maximum and back");
  }
  const hysteresis::ReferenceCurveFit fit = hysteresis::fit_reference_curves(u, y, degree);
  const double v_min = *std::min_element(u.begin(), u.end());
  const double v_max = *std::max_element(u.begin(), u.end());

  // Build the block as a scenario would: this checks that both curves rise over the range
  // (the block's own validation), and gives the model error over the whole record.
  Parameters params;
  params.set("ascending", fit.ascending);
  params.set("descending", fit.descending);
  params.set("range", std::vector<double>{v_min, v_max});
  std::vector<double> model;
  try {
    auto block = make_block("hysteresis.memory_polynomial", o.block_name, params);
    model = simulate(*block, u);
  } catch (const ParameterError& e) {
    user_error("the fitted reference curves are not a valid hysteresis.memory_polynomial: " +
                   e.parameter() + ": " + e.message(),
               "the record must be a major loop (minimum → maximum → minimum); try a lower "
               "--degree");
  }
  const hysteresis::FitErrors err = hysteresis::fit_errors(
      y, Eigen::Map<const Eigen::VectorXd>(model.data(), static_cast<Eigen::Index>(model.size())));
  std::string summary = source_line(o, u.size());
  summary += "# reference curves of degree " + std::to_string(degree) + " over [" + show(v_min) +
             ", " + show(v_max) + "] V: RMS residual ascending " + show(fit.rms_ascending) +
             ", descending " + show(fit.rms_descending) + " (output units)\n";
  summary += "# model over the record (unlimited memory): max " + show(err.max_percent) +
             " % of max |y| (max |e| = " + show(err.max_abs) +
             "), mean |e| = " + show(err.mean_abs) + ", RMS = " + show(err.rms) + "\n";
  if (reversals > 1) {
    summary += "# note: the input reverses " + std::to_string(reversals) +
               " times; the fit uses every rising and every falling sample as if they were "
               "on the reference curves\n";
  }
  std::string toml =
      "[[block]]\nname = \"" + o.block_name + "\"\ntype = \"hysteresis.memory_polynomial\"\n";
  toml += list_line("ascending", fit.ascending);
  toml += list_line("descending", fit.descending);
  toml += list_line("range", {v_min, v_max});
  return emit(o, summary, toml);
}

/// `identify second_order | transfer_function`: the plant fit, its TOML block, the RMS residual
/// and the conditioning.
int identify_plant(const Options& o) {
  const identify::LoggedPair pair = identify::read_logged_pair(o.file, o.input, o.output, true);
  identify::PlantFitOptions opt;
  opt.from = o.from;
  opt.to = o.to;
  opt.method = o.method;
  opt.hold_input = o.interpolation == "hold";
  opt.max_evals = o.max_evals;
  const identify::PlantFit fit = o.model == "second_order"
                                     ? identify::fit_second_order(pair, opt)
                                     : identify::fit_transfer_function(pair, o.order, opt);
  std::string summary = source_line(o, pair.u.size());
  summary += "# " + fit.type + " fitted through the fit scenario (trajectory.from_file → model → " +
             "metrics.tracking_error): " + std::to_string(fit.evaluations) + " runs, " +
             fit.algorithm + " (" + fit.return_code + ")\n";
  summary += "# RMS residual = " + show(fit.rms_residual) + " (output units; " + show(o.from) +
             " s to the window's end, " + std::to_string(fit.samples) + " samples), " +
             show(fit.output_rms > 0.0 ? 100.0 * fit.rms_residual / fit.output_rms : 0.0) +
             " % of the output's RMS\n";
  summary += "# conditioning: cond(JᵀJ) = " + show(fit.condition_number) +
             " (J = ∂residual/∂ln p at the optimum)\n";
  summary += "#   parameter        value          sensitivity   rel. std. error\n";
  for (const identify::FittedValue& v : fit.values) {
    char line[160];
    std::snprintf(line, sizeof line, "#   %-14s %-14.8g %-13.4g %.3g\n", v.name.c_str(), v.value,
                  v.sensitivity, v.uncertainty);
    summary += line;
  }
  std::string toml = "[[block]]\nname = \"" + o.block_name + "\"\ntype = \"" + fit.type + "\"\n";
  for (const auto& [name, value] : fit.params) {
    if (const auto* d = std::get_if<double>(&value)) {
      toml += name + " = " + num(*d) + "\n";
    } else if (const auto* v = std::get_if<std::vector<double>>(&value)) {
      toml += list_line(name, *v);
    }
  }
  return emit(o, summary, toml);
}

/// `--shape FILE.csv` of `identify beam`: rows `x,mode,value` (x from the clamped end in m, the
/// mode 1 … K, the measured amplitude w_max^(r)E(x) in m; a header row and `#` lines are
/// skipped). Every mode needs a value at the same points; they become BeamMeasurement's points
/// (sorted) and shapes.
void read_shape_points(const std::string& path, identify::BeamMeasurement& m) {
  std::ifstream in(path);
  if (!in) user_error("--shape: cannot open '" + path + "'", "check the path");
  const std::size_t modes = m.frequencies.size();
  std::map<double, std::vector<std::optional<double>>> rows;  // x → value per mode
  std::string line;
  std::size_t line_no = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.back() == '\r') line.pop_back();
    if (header_allowed && !std::isdigit(static_cast<unsigned char>(line[first])) &&
        line[first] != '-' && line[first] != '+' && line[first] != '.') {
      header_allowed = false;  // the header row, "x,mode,value"
      continue;
    }
    header_allowed = false;
    const std::vector<double> v = parse_list(line, where);
    if (v.size() != 3) {
      user_error(where + ": has " + std::to_string(v.size()) + " fields, expected 3",
                 "write one point of one mode per row: x (m), mode (1 … " + std::to_string(modes) +
                     "), value (m)");
    }
    const double x = v[0];
    const double mode = v[1];
    if (!(mode >= 1.0 && mode <= static_cast<double>(modes)) || mode != std::floor(mode)) {
      user_error(where + ": mode " + show(mode) + " is not one of 1 … " + std::to_string(modes),
                 "the modes are numbered as --frequencies lists them");
    }
    auto& row = rows[x];
    row.resize(modes);
    auto& cell = row[static_cast<std::size_t>(mode) - 1];
    if (cell) {
      user_error(where + ": mode " + show(mode) + " at x = " + show(x) + " is given twice",
                 "give each point of each mode once");
    }
    cell = v[2];
  }
  if (rows.empty()) {
    user_error("--shape: '" + path + "' has no data rows",
               "write a header `x,mode,value` and one row per point and mode");
  }
  m.shapes.assign(modes, {});
  for (const auto& [x, values] : rows) {
    for (std::size_t r = 0; r < modes; ++r) {
      if (!values[r]) {
        user_error("--shape: '" + path + "' has no value of mode " + std::to_string(r + 1) +
                       " at x = " + show(x),
                   "every mode needs a value at every point (6.19)");
      }
      m.shapes[r].push_back(*values[r]);
    }
    m.points.push_back(x);
  }
}

/// `identify beam`: Table 6.1's variables fitted to measured frequencies (and, with --shape,
/// mode-shape points) with (6.19).
int identify_beam(const Options& o) {
  identify::BeamMeasurement m;
  m.frequencies = parse_list(o.frequencies, "--frequencies");
  for (const double f : m.frequencies) {
    if (!(f > 0.0)) user_error("--frequencies: every frequency must be > 0 (got " + show(f) + ")");
  }
  if (!o.shape_file.empty()) read_shape_points(o.shape_file, m);
  if (o.weight_given && o.shape_file.empty()) {
    user_error("--weight weighs the shape points of (6.19): it needs --shape",
               "without shape points the error is the frequencies' alone");
  }
  m.weight = o.weight;
  const bool with_shapes = !m.points.empty();
  const bool discontinuous = o.beam_model == "discontinuous";
  const identify::BeamFit fit = identify::fit_beam(m, discontinuous, o.method, o.max_evals);
  const identify::BeamBox box = identify::table_6_1_box(discontinuous, with_shapes);
  std::string summary = "# piezosim identify beam (" + o.beam_model +
                        " model, Table 6.1's box): " + std::to_string(fit.evaluations) +
                        " evaluations, " + fit.algorithm + " (" + fit.return_code + ")\n";
  summary += "# error (6.19) = " + show(fit.error) + " % " +
             (with_shapes ? "(frequencies and " + std::to_string(m.points.size()) +
                                " shape points per mode, W = " + show(m.weight) + ")"
                          : std::string("(frequencies only)")) +
             "\n";
  for (std::size_t r = 0; r < m.frequencies.size(); ++r) {
    summary += "#   mode " + std::to_string(r + 1) + ": measured " + show(m.frequencies[r]) +
               " Hz, model " + show(fit.frequencies[r]) + " Hz\n";
  }
  for (std::size_t i = 0; i < box.names.size(); ++i) {
    summary += "#   " + box.names[i] + " = " + show(fit.x[i]) + " " + box.units[i] + "  (bounds " +
               show(box.lower[i]) + " … " + show(box.upper[i]) + ")\n";
  }
  const identify::BeamParameters& p = fit.parameters;
  std::vector<double> lengths = {p.length};
  if (discontinuous) {
    lengths = {p.steps[0], p.steps[1] - p.steps[0], p.length - p.steps[1]};
  }
  std::string toml = "[[block]]\nname = \"" + o.block_name + "\"\ntype = \"plant.stepped_beam\"\n";
  toml += list_line("lengths", lengths);
  toml += list_line("mass_over_rigidity", p.mass_over_rigidity);
  if (!p.rigidity_ratios.empty()) toml += list_line("rigidity_ratios", p.rigidity_ratios);
  toml += "ends = \"clamped-free\"\nmodes = " + std::to_string(m.frequencies.size()) + "\n";
  return emit(o, summary, toml);
}

int identify_hysteresis(const Options& o) {
  identify::LoggedPair pair = identify::read_logged_pair(o.file, o.input, o.output, false);
  return o.model == "pi" ? identify_pi(o, pair.u, pair.y)
                         : identify_memory_polynomial(o, pair.u, pair.y);
}

/// `identify beam`'s options (it reads no run file: no add_common).
void add_beam_options(CLI::App& beam, Options& o) {
  beam.add_option("--frequencies", o.frequencies, "the measured natural frequencies (Hz)")
      ->type_name("F1,F2,...")
      ->required();
  beam.add_option("--model", o.beam_model,
                  "discontinuous (three segments, Table 6.1) or uniform (one segment)")
      ->check(CLI::IsMember({"discontinuous", "uniform"}))
      ->capture_default_str();
  beam.add_option("--shape", o.shape_file,
                  "measured mode-shape points (Eq. 6.19), a CSV file: a header `x,mode,value`,\n"
                  "then x (m), mode (1 … K), amplitude (m) per row; every mode at the same points")
      ->type_name("FILE.csv");
  beam.add_option("--weight", o.weight,
                  "W of (6.19), the shapes' share of the error (the frequencies': 1 − W)")
      ->check(CLI::Range(0.0, 1.0))
      ->type_name("W")
      ->capture_default_str();
  beam.add_option("--method", o.method, "the optimiser (default global)")->type_name("NAME");
  beam.add_option("--max-evals", o.max_evals, "evaluations the optimiser may make")
      ->check(CLI::Range(10, 10000000));
  beam.add_option("--block-name", o.block_name, "name of the printed [[block]]")->type_name("NAME");
  beam.add_option("-o", o.out_file, "write the [[block]] to this file")->type_name("FILE.toml");
  beam.footer("exit status: 0 ok, 2 user error, 3 run failure");
}

/// The models of `piezosim identify`, one subcommand each: its name, its help and its options.
/// A model's hidden options are another model's, so that the error names their model.
struct ModelCommand {
  const char* name;
  const char* description;
  void (*add_options)(CLI::App& sub, Options& o, Bound& b);
};

const ModelCommand kModels[] = {
    {"pi",
     "Non-negative least squares for the weights of the play operators with the given\n"
     "thresholds (V): the classical Prandtl-Ishlinskii operator by default, the modified one\n"
     "with --modified, --eta-search or --eta (Sec. 2.2.4).",
     [](CLI::App& sub, Options& o, Bound& b) {
       add_common(sub, o);
       add_pi_options(sub, b, true);
       add_degree_option(sub, b, false);
     }},
    {"memory_polynomial",
     "Least-squares polynomials through the rising and the falling samples of a major loop: the\n"
     "reference curves f_a, f_d of hysteresis.memory_polynomial.",
     [](CLI::App& sub, Options& o, Bound& b) {
       add_common(sub, o);
       add_degree_option(sub, b, true);
       add_pi_options(sub, b, false);
     }},
    {"second_order",
     "Fits wn, zeta and gain of plant.second_order (Eq. 3.4) to the logged pair; prints the\n"
     "block, the RMS residual and the fit's conditioning (cond(JtJ), each parameter's\n"
     "relative sensitivity and standard error). docs/identification.md has the steps.",
     [](CLI::App& sub, Options& o, Bound& b) {
       add_common(sub, o);
       add_plant_options(sub, o, b);
     }},
    {"transfer_function",
     "Fits num and den of plant.transfer_function with --order N poles (strictly proper),\n"
     "parameterised stably: second-order factors (and one first-order factor for an odd N)\n"
     "with positive frequencies and damping, so every pole stays in the left half plane.",
     [](CLI::App& sub, Options& o, Bound& b) {
       add_common(sub, o);
       add_plant_options(sub, o, b);
       sub.add_option("--order", o.order, "number of poles N")
           ->check(CLI::Range(1, 8))
           ->capture_default_str();
     }},
    {"beam",
     "Fits the segment lengths and property ratios of plant.stepped_beam (ratio form,\n"
     "clamped-free) to measured natural frequencies (and mode-shape points, --shape) with the\n"
     "weighted error (6.19), by a global method bounded as Table 6.1 bounds them, then a local\n"
     "polish (issue 14).",
     [](CLI::App& sub, Options& o, Bound& /*b*/) { add_beam_options(sub, o); }},
};

}  // namespace

int command_identify(const std::vector<std::string>& args) {
  const auto app = make_command(
      "identify",
      "Fits a model to two logged signals of a run file (dataset paths such as /signals/u/y,\n"
      "both logged on one rate):\n"
      "  piezosim identify pi RUN.h5 --input PATH --output PATH --thresholds R0,R1,... [...]\n"
      "  piezosim identify memory_polynomial RUN.h5 --input PATH --output PATH [--degree 3]\n"
      "  piezosim identify second_order RUN.h5 --input PATH --output PATH [--from T0 --to T1]\n"
      "  piezosim identify transfer_function RUN.h5 --input PATH --output PATH --order N\n"
      "  piezosim identify beam --frequencies F1,F2,F3 [--shape POINTS.csv] [--model …]\n"
      "pi and memory_polynomial fit hysteresis (the record starting from rest at the lowest\n"
      "input); second_order and transfer_function fit a linear plant by running it on the\n"
      "logged input (trajectory.from_file) and minimising metrics.tracking_error against the\n"
      "logged output; beam fits a stepped cantilever to measured frequencies and mode-shape\n"
      "points (Eq. 6.19).\n"
      "Each prints its fit error and a [[block]] for a scenario, to stdout or\n"
      "to -o FILE.toml. `piezosim identify MODEL --help` shows a model's options.");
  app->require_subcommand(1);
  Options o;
  // One Bound per model: each subcommand's options are its own CLI::Option objects.
  std::array<Bound, std::size(kModels)> bound;
  std::vector<CLI::App*> models;
  std::string model_names;
  for (std::size_t i = 0; i < std::size(kModels); ++i) {
    CLI::App* sub = app->add_subcommand(kModels[i].name, kModels[i].description);
    kModels[i].add_options(*sub, o, bound[i]);
    models.push_back(sub);
    model_names += std::string(i == 0                        ? ""
                               : i + 1 == std::size(kModels) ? " and "
                                                             : ", ") +
                   kModels[i].name;
  }

  if (!args.empty() && args.front() == "help") {
    std::cout << app->help();
    return kExitOk;
  }
  const auto is_model = [&models](const std::string& word) {
    return std::any_of(models.begin(), models.end(),
                       [&word](const CLI::App* m) { return m->get_name() == word; });
  };
  if (!args.empty() && !args.front().empty() && args.front()[0] != '-' && !is_model(args.front())) {
    return usage_error(
        *app, "identify: unknown model '" + args.front() + "': the models are " + model_names);
  }
  if (!args.empty() && args.front() == "beam") {
    o.method = "global";  // the defaults of a global fit (before parsing: flags override)
    o.max_evals = 4000;
  }
  if (const auto status = parse_command_line(*app, args)) return *status;
  try {
    std::size_t chosen = 0;
    for (std::size_t i = 0; i < models.size(); ++i) {
      if (models[i]->parsed()) chosen = i;
    }
    o.model = models[chosen]->get_name();
    const CLI::App* sub = app->get_subcommand(o.model);
    if (const std::vector<std::string> rest = sub->remaining(); !rest.empty()) {
      const std::string& a = rest.front();
      if (!a.empty() && a[0] == '-') {
        user_error("identify: unknown option '" + a + "'",
                   "`piezosim identify " + o.model + " --help`");
      }
      user_error("identify: unexpected argument '" + a + "'",
                 "`piezosim identify " + o.model + " --help`");
    }
    if (o.model == "beam") {
      if (o.block_name.empty()) o.block_name = "probe";
      o.weight_given = sub->get_option("--weight")->count() > 0;
      if (!valid_block_name(o.block_name)) {
        user_error("--block-name: '" + o.block_name + "' is not a block name",
                   "use letters, digits and '_'");
      }
      return identify_beam(o);
    }
    check_options(o, bound[chosen]);
    if (o.model == "second_order" || o.model == "transfer_function") return identify_plant(o);
    return identify_hysteresis(o);
  } catch (const IdentifyError& e) {
    std::cerr << "piezosim: error: " << e.what << "\n";
    if (!e.hint.empty()) std::cerr << "  hint: " << e.hint << "\n";
    return kExitUser;
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  } catch (const std::exception& e) {
    std::cerr << "piezosim: identify failed: " << e.what() << "\n";
    return kExitRun;
  }
}

}  // namespace piezosim::cli
