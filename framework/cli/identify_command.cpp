// `piezosim identify`: fits hysteresis parameters to logged input/output data (§2.2.4, §2.3.3).
//
//   piezosim identify pi RUN.h5 --input /signals/u/y --output /signals/stage/y
//                     --thresholds 0,1,2,... [--modified] [--eta-search common|per-operator]
//                     [--eta LIST] [--offset] [--block-name NAME] [-o FILE.toml]
//   piezosim identify memory_polynomial RUN.h5 --input ... --output ... [--degree 3]
//                     [--block-name NAME] [-o FILE.toml]
//
// The fit (blocks/hysteresis/pi_identification.hpp) runs on the logged samples as they are; the
// paper's error figures (e_max/x_max in %, the mean of |e|) and the RMS are printed as TOML
// comments, followed by a [[block]] ready to paste into a scenario (or written to -o FILE).
// Exit status: 0 ok, 2 user error (options, file, dataset paths, lengths, thresholds, data
// that cannot be fitted), 3 an unexpected failure of the fit.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/hysteresis/pi_identification.hpp"
#include "framework/block_factory.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/error.hpp"
#include "output/hdf5_reader.hpp"

namespace piezosim::cli {

namespace {

const char* kIdentifyUsage =
    "usage: piezosim identify pi RUN.h5 --input PATH --output PATH --thresholds R0,R1,...\n"
    "                         [--modified] [--eta-search common|per-operator] [--eta LIST]\n"
    "                         [--offset] [--block-name NAME] [-o FILE.toml]\n"
    "       piezosim identify memory_polynomial RUN.h5 --input PATH --output PATH [--degree 3]\n"
    "                         [--block-name NAME] [-o FILE.toml]\n"
    "\n"
    "Fits a hysteresis model to two logged signals of a run file (dataset paths such as\n"
    "/signals/u/y; both logged on one rate, the record starting from rest at the lowest input).\n"
    "\n"
    "pi                 non-negative least squares for the weights of the play operators with\n"
    "                   the given thresholds (V): the classical operator by default\n"
    "  --modified       the modified operator: also search the descending factors eta\n"
    "  --eta-search M   per-operator (default: one eta per operator, as Table 2.1) or common\n"
    "  --eta LIST       the modified operator with fixed eta (one value, or one per threshold;\n"
    "                   0 is the paper's 'conventional' one-sided play)\n"
    "  --offset         also fit a constant output offset (the paper's 'adjustable offset')\n"
    "memory_polynomial  least-squares polynomials through the rising and the falling samples of\n"
    "                   a major loop: the reference curves f_a, f_d of "
    "hysteresis.memory_polynomial\n"
    "  --degree N       polynomial degree (default 3, Eq. (2.23)-(2.24))\n"
    "\n"
    "Prints the fit error (max % = 100 max|e| / max|y|, mean |e|, RMS) and a [[block]] for a\n"
    "scenario, to stdout or to -o FILE.toml.\n";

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
};

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  o.model = args.front();
  if (o.model != "pi" && o.model != "memory_polynomial") {
    user_error("identify: unknown model '" + o.model + "'",
               "the models are 'pi' and 'memory_polynomial'; `piezosim identify --help`");
  }
  const bool pi = o.model == "pi";
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) user_error(a + " needs a value", "`piezosim identify --help`");
      return args[++i];
    };
    const auto only_pi = [&]() {
      if (!pi) user_error(a + " applies to 'identify pi' only", "`piezosim identify --help`");
    };
    if (a == "--input") {
      o.input = value();
    } else if (a == "--output") {
      o.output = value();
    } else if (a == "-o") {
      o.out_file = value();
    } else if (a == "--block-name") {
      o.block_name = value();
    } else if (a == "--thresholds") {
      only_pi();
      o.thresholds = value();
    } else if (a == "--modified") {
      only_pi();
      o.modified = true;
    } else if (a == "--eta-search") {
      only_pi();
      o.eta_search = value();
    } else if (a == "--eta") {
      only_pi();
      o.eta = value();
    } else if (a == "--offset") {
      only_pi();
      o.offset = true;
    } else if (a == "--degree") {
      if (pi) user_error("--degree applies to 'identify memory_polynomial' only");
      o.degree = value();
    } else if (!a.empty() && a[0] == '-') {
      user_error("identify: unknown option '" + a + "'", "`piezosim identify --help`");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      user_error("identify: unexpected argument '" + a + "'", "`piezosim identify --help`");
    }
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
  if (o.block_name.empty()) o.block_name = pi ? "pi" : "hysteresis";
  if (!valid_block_name(o.block_name)) {
    user_error("--block-name: '" + o.block_name + "' is not a block name",
               "use letters, digits and '_'");
  }
  return o;
}

/// The signals of the run file, for messages.
std::string available_signals(const Hdf5Reader& reader) {
  const std::vector<std::string> names = reader.datasets("/signals");
  if (names.empty()) return "the file has no /signals datasets";
  std::string s = "the signals in " + reader.path() + " are:";
  for (const std::string& n : names) s += "\n    " + n;
  return s;
}

std::vector<double> read_signal(const Hdf5Reader& reader, const std::string& path,
                                const std::string& option) {
  if (path.empty() || path.front() != '/') {
    user_error(option + ": '" + path + "' is not an absolute dataset path",
               "write it as /signals/<block>/<port>; " + available_signals(reader));
  }
  if (!reader.has_dataset(path)) {
    user_error(option + ": no dataset '" + path + "' in " + reader.path(),
               available_signals(reader));
  }
  const Hdf5Matrix m = reader.read(path);
  if (m.cols != 1) {
    user_error(option + ": '" + path + "' has width " + std::to_string(m.cols) +
                   "; identify needs a scalar signal",
               "split the vector with a math.demux block and log one element");
  }
  std::vector<double> v = m.column(0);
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      user_error(option + ": '" + path + "' holds a non-finite value at row " + std::to_string(k));
    }
  }
  return v;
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

}  // namespace

int command_identify(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cerr << kIdentifyUsage;
    return kExitUser;
  }
  // `identify --help`, and `identify pi --help` / `identify memory_polynomial -h` alike.
  const auto is_help = [](const std::string& a) { return a == "--help" || a == "-h"; };
  if (args.front() == "help" || std::any_of(args.begin(), args.end(), is_help)) {
    std::cout << kIdentifyUsage;
    return kExitOk;
  }
  try {
    const Options o = parse_options(args);
    std::optional<Hdf5Reader> reader;
    try {
      reader.emplace(o.file);
    } catch (const Error& e) {
      user_error(std::string("cannot open the run file: ") + e.what(),
                 "pass the .h5 file written by `piezosim run`");
    }
    std::vector<double> u, y;
    try {
      u = read_signal(*reader, o.input, "--input");
      y = read_signal(*reader, o.output, "--output");
    } catch (const Error& e) {
      user_error(e.what());
    }
    if (u.size() != y.size()) {
      user_error("--input " + o.input + " has " + std::to_string(u.size()) + " rows but --output " +
                     o.output + " has " + std::to_string(y.size()),
                 "log both signals on one rate: give [log] a period");
    }
    if (u.empty()) user_error("the signals are empty; nothing to identify");
    return o.model == "pi" ? identify_pi(o, u, y) : identify_memory_polynomial(o, u, y);
  } catch (const IdentifyError& e) {
    std::cerr << "piezosim: error: " << e.what << "\n";
    if (!e.hint.empty()) std::cerr << "  hint: " << e.hint << "\n";
    return kExitUser;
  } catch (const std::exception& e) {
    std::cerr << "piezosim: identify failed: " << e.what() << "\n";
    return kExitRun;
  }
}

}  // namespace piezosim::cli
