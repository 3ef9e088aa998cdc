// `piezosim mass-from-shift FILE.toml --block NAME --before F1,F2,… --after F1,F2,… [--mode R]
//  [--frequency-uncertainty HZ] [--tip-mass-per-length KG_PER_M] [--set KEY=VALUE …]`
//
// §6.5: the tip mass whose model frequency shifts match the measured ones. The shifts are
// compared as relative shifts Δf_r/f_r, since a model's own frequencies differ from a real
// probe's: with the block's beam (its own tip mass as the "before" state μ₀), find the added
// μ = m_e/(m_N L) such that f_r(μ₀ + μ)/f_r(μ₀) − 1 = after_r/before_r − 1, for one mode
// (--mode, a root) or all given modes (least squares, a one-dimensional minimum).
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/diagram.hpp"
#include "framework/error.hpp"
#include "framework/modal/modal_structure.hpp"
#include "framework/modal/stepped_beam.hpp"
#include "framework/scenario.hpp"

namespace piezosim::cli {

namespace {
/// An error found after parsing (the scenario's block, the modes given), reported as a usage
/// error of the command.
struct MassError {
  std::string what;
};
[[noreturn]] void fail(std::string what) { throw MassError{std::move(what)}; }

struct MassOptions {
  std::string file;
  std::string block;
  std::vector<std::string> overrides;
  std::vector<double> before, after;
  int mode = 0;  // 0: every mode given
  double frequency_uncertainty = 1.0;
  double tip_mass_per_length = 0.0;
};

/// The options of `piezosim mass-from-shift`, declared into `o`.
std::unique_ptr<CLI::App> mass_command_line(MassOptions& o) {
  auto app = make_command(
      "mass-from-shift",
      "Fits the tip mass added to the plant.stepped_beam NAME from measured resonance shifts (Hz,\n"
      "modes 1, 2, ... in order), as relative shifts: one mode (--mode R, 1-based) or all given\n"
      "modes by least squares. Prints mass_ratio = mu = m_e/(m_N L), and mass = ... kg when the\n"
      "block's masses are absolute or --tip-mass-per-length gives m_N; the per-mode sensitivity\n"
      "df_r/dmu; and the estimate's uncertainty propagated from --frequency-uncertainty (on\n"
      "every measured frequency) and, with several modes, from the fit's residuals.");
  app->add_option("FILE", o.file, "the scenario (.toml)")->required();
  app->add_option("--block", o.block, "the plant.stepped_beam of the scenario")
      ->required()
      ->type_name("NAME");
  const auto frequencies = [&](const char* name, std::vector<double>& into, const char* what) {
    app->add_option(name, into, what)
        ->required()
        ->delimiter(',')
        ->allow_extra_args(false)
        ->check(positive_finite())
        ->type_name("F1,F2,...");
  };
  frequencies("--before", o.before, "the measured resonances before the mass was added (Hz)");
  frequencies("--after", o.after, "the same modes' resonances after (Hz)");
  app->add_option("--mode", o.mode, "fit this mode only (1-based; default: every mode given)")
      ->check(CLI::Range(1, 1000))
      ->type_name("R");
  app->add_option("--frequency-uncertainty", o.frequency_uncertainty,
                  "the uncertainty of every measured frequency (Hz)")
      ->check(positive_finite())
      ->capture_default_str()
      ->type_name("HZ");
  app->add_option("--tip-mass-per-length", o.tip_mass_per_length,
                  "m_N (kg/m), to print the mass in kg when the block's masses are relative")
      ->check(positive_finite())
      ->type_name("KG_PER_M");
  add_set_option(*app, o.overrides);
  return app;
}

/// The model's frequencies with the tip mass ratio μ_total.
class TipMassModel {
 public:
  TipMassModel(modal::SteppedBeamProperties beam, int modes)
      : beam_(std::move(beam)),
        modes_(modes),
        scale_(beam_.mass_per_length.back() * beam_.total_length()) {}
  double base_ratio() const { return beam_.tip_mass / scale_; }
  std::vector<double> frequencies(double ratio) const {
    modal::SteppedBeamProperties b = beam_;
    b.tip_mass = ratio * scale_;
    const modal::SteppedBeamModes m(b, modes_);
    std::vector<double> f(static_cast<std::size_t>(modes_));
    for (int r = 0; r < modes_; ++r)
      f[static_cast<std::size_t>(r)] = m.omega(r) / (2.0 * std::numbers::pi);
    return f;
  }

 private:
  modal::SteppedBeamProperties beam_;
  int modes_;
  double scale_;  // m_N L, in the block's mass unit
};
}  // namespace

int command_mass_from_shift(const std::vector<std::string>& args) {
  MassOptions o;
  const auto app = mass_command_line(o);
  if (const auto status = parse_command_line(*app, args)) return *status;
  const std::string& block = o.block;
  const std::vector<double>& before = o.before;
  const std::vector<double>& after = o.after;
  const int mode = o.mode;
  const double df = o.frequency_uncertainty;
  try {
    if (before.size() != after.size()) {
      fail("--before has " + std::to_string(before.size()) + " frequencies, --after " +
           std::to_string(after.size()) + ": give the same modes in both");
    }
    if (before.size() > 1000) fail("give at most 1000 modes");
    const int count = static_cast<int>(before.size());
    if (mode > count) {
      fail("--mode " + std::to_string(mode) + " is not among the " + std::to_string(count) +
           " modes given");
    }

    const Scenario sc = load_scenario(o.file, o.overrides);
    const auto diagram = Diagram::build(sc);
    const modal::ModalStructure* structure = nullptr;
    for (const auto& node : diagram->nodes()) {
      if (node.block->name() == block) {
        structure = dynamic_cast<const modal::ModalStructure*>(node.block.get());
        if (structure == nullptr || structure->beam_modes() == nullptr) {
          fail("block '" + block + "' is a " + node.block->type() + ", not a plant.stepped_beam");
        }
      }
    }
    if (structure == nullptr) fail("the scenario has no block '" + block + "'");
    const modal::SteppedBeamModes& beam = *structure->beam_modes();

    const TipMassModel model(beam.beam(), count);
    const double mu0 = model.base_ratio();
    const std::vector<double> f0 = model.frequencies(mu0);
    std::vector<double> measured(static_cast<std::size_t>(count));
    std::vector<double> sigma(static_cast<std::size_t>(count));
    for (std::size_t r = 0; r < measured.size(); ++r) {
      measured[r] = after[r] / before[r] - 1.0;
      // δ(a/b − 1) from δa = δb = df: (df/b)·√(1 + (a/b)²).
      sigma[r] = df / before[r] * std::sqrt(1.0 + std::pow(after[r] / before[r], 2));
    }
    const auto shifts = [&](double mu) {
      const std::vector<double> f = model.frequencies(mu0 + mu);
      std::vector<double> s(f.size());
      for (std::size_t r = 0; r < f.size(); ++r) s[r] = f[r] / f0[r] - 1.0;
      return s;
    };
    // Sensitivities at the fitted point by central differences in μ.
    const auto jacobian = [&](double mu) {
      const double h = 1e-5 + 1e-4 * std::abs(mu);
      const std::vector<double> hi = shifts(mu + h);
      const std::vector<double> lo = shifts(std::max(mu - h, -mu0));
      const double width = mu + h - std::max(mu - h, -mu0);
      std::vector<double> j(hi.size());
      for (std::size_t r = 0; r < j.size(); ++r) j[r] = (hi[r] - lo[r]) / width;
      return j;
    };
    const std::vector<int> used = [&] {
      std::vector<int> u;
      for (int r = 0; r < count; ++r) {
        if (mode == 0 || mode == r + 1) u.push_back(r);
      }
      return u;
    }();
    const auto cost = [&](double mu) {
      const std::vector<double> s = shifts(mu);
      double sum = 0.0;
      for (int r : used) {
        const double e = (s[static_cast<std::size_t>(r)] - measured[static_cast<std::size_t>(r)]) /
                         sigma[static_cast<std::size_t>(r)];
        sum += e * e;
      }
      return sum;
    };
    // Bracket: grow μ until every used model shift is below the measured one.
    double hi = 1e-3;
    for (int iter = 0; iter < 60; ++iter) {
      const std::vector<double> s = shifts(hi);
      bool below = true;
      for (int r : used)
        below = below && s[static_cast<std::size_t>(r)] <= measured[static_cast<std::size_t>(r)];
      if (below) break;
      hi *= 2.0;
    }
    double mu = 0.0;
    if (used.size() == 1) {
      const std::size_t r = static_cast<std::size_t>(used.front());
      const auto g = [&](double m) { return shifts(m)[r] - measured[r]; };
      if (g(0.0) <= 0.0) {
        mu = 0.0;  // the measured frequency did not fall: no mass added
      } else {
        std::uintmax_t iterations = 100;
        const auto [a, b] = boost::math::tools::toms748_solve(
            g, 0.0, hi, boost::math::tools::eps_tolerance<double>(40), iterations);
        mu = 0.5 * (a + b);
      }
    } else {
      std::uintmax_t iterations = 200;
      mu = boost::math::tools::brent_find_minima(cost, 0.0, hi, 40, iterations).first;
    }

    const std::vector<double> j = jacobian(mu);
    const std::vector<double> j0 = jacobian(0.0);
    double information = 0.0;
    for (int r : used) {
      information +=
          std::pow(j[static_cast<std::size_t>(r)] / sigma[static_cast<std::size_t>(r)], 2);
    }
    const double mu_sigma = 1.0 / std::sqrt(information);

    std::printf("block %s: %d modes, model frequencies before", block.c_str(), count);
    for (double f : f0) std::printf(" %.6g", f);
    std::printf(" Hz (tip mass ratio %.6g)\n", mu0);
    std::printf(
        "mode  measured df/f    model df/f at fit   df_r/dmu (model, Hz)  "
        "(1/f)df_r/dmu\n");
    const std::vector<double> s = shifts(mu);
    for (int r = 0; r < count; ++r) {
      const auto i = static_cast<std::size_t>(r);
      std::printf("%-4d  %-15.6g  %-18.6g  %-20.6g  %.6g%s\n", r + 1, measured[i], s[i],
                  j0[i] * f0[i], j0[i], (mode == 0 || mode == r + 1) ? "" : "  (not fitted)");
    }
    int most = 0;
    for (int r = 1; r < count; ++r) {
      if (std::abs(j0[static_cast<std::size_t>(r)]) > std::abs(j0[static_cast<std::size_t>(most)]))
        most = r;
    }
    std::printf("most sensitive mode: %d\n", most + 1);
    std::printf("mass_ratio = %.6g\n", mu);
    std::printf("uncertainty (from ±%g Hz on each frequency): ±%.3g\n", df, mu_sigma);
    if (used.size() > 1) {
      double rss = 0.0;
      for (int r : used)
        rss += std::pow(s[static_cast<std::size_t>(r)] - measured[static_cast<std::size_t>(r)], 2);
      double jj = 0.0;
      for (int r : used) jj += std::pow(j[static_cast<std::size_t>(r)], 2);
      const double se = std::sqrt(rss / static_cast<double>(used.size() - 1) / jj);
      std::printf("uncertainty (from the fit's residuals): ±%.3g\n", se);
    }
    double m_n = 0.0;
    if (structure->absolute_masses()) m_n = beam.beam().mass_per_length.back();
    if (o.tip_mass_per_length > 0.0) m_n = o.tip_mass_per_length;
    if (m_n > 0.0) {
      const double l = beam.beam().total_length();
      std::printf("mass = %.6g kg (m_N = %.6g kg/m, L = %.6g m), ±%.3g kg\n", mu * m_n * l, m_n, l,
                  mu_sigma * m_n * l);
    } else {
      std::printf(
          "mass: the block's masses are relative (ratio form); give "
          "--tip-mass-per-length m_N (kg/m) for kg\n");
    }
    return kExitOk;
  } catch (const MassError& e) {
    return usage_error(*app, e.what);
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
}

}  // namespace piezosim::cli
