#include "framework/identify/beam_fit.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "framework/error.hpp"
#include "framework/modal/stepped_beam.hpp"
#include "framework/tune/optimizer.hpp"

namespace piezosim::identify {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMicro = 1e-6;

[[noreturn]] void fail(std::string what, std::string hint = {}) {
  throw UserError(SourceLocation{"identify beam", 0, 0}, std::move(what), std::move(hint));
}
}  // namespace

BeamPrediction predict_beam(const BeamParameters& p, int modes, const std::vector<double>& points) {
  BeamPrediction out;
  modal::SteppedBeamProperties beam;
  if (p.steps.empty()) {
    beam.lengths = {p.length};
  } else {
    beam.lengths = {p.steps[0], p.steps[1] - p.steps[0], p.length - p.steps[1]};
  }
  // Ratio form (as plant.stepped_beam reads it): EI_1 = 1 N·m², EI_{n+1} = ratio_n·EI_n,
  // m_n = (m/EI)_n · EI_n.
  double ei = 1.0;
  for (std::size_t n = 0; n < beam.lengths.size(); ++n) {
    if (n > 0) ei *= p.rigidity_ratios[n - 1];
    beam.flexural_rigidity.push_back(ei);
    beam.mass_per_length.push_back(p.mass_over_rigidity[n] * ei);
  }
  try {
    const modal::SteppedBeamModes m(beam, modes);
    if (m.count() < modes) return {};
    const double length = beam.total_length();
    for (int r = 0; r < modes; ++r) {
      out.frequencies.push_back(m.omega(r) / (2.0 * std::numbers::pi));
      const double tip = m.shape(r, length);
      std::vector<double> shape;
      shape.reserve(points.size());
      for (const double x : points) shape.push_back(m.shape(r, x) / tip);
      out.shapes.push_back(std::move(shape));
    }
  } catch (const std::exception&) {
    return {};
  }
  return out;
}

double beam_error(const BeamParameters& p, const BeamMeasurement& m) {
  const auto k = static_cast<int>(m.frequencies.size());
  const bool shapes = !m.points.empty();
  const BeamPrediction t = predict_beam(p, k, shapes ? m.points : std::vector<double>{});
  if (static_cast<int>(t.frequencies.size()) != k) return kInf;
  double freq = 0.0;
  for (int r = 0; r < k; ++r) {
    const auto ur = static_cast<std::size_t>(r);
    freq += std::abs((m.frequencies[ur] - t.frequencies[ur]) / m.frequencies[ur]);
  }
  if (!shapes) return 100.0 * freq / k;
  double shape = 0.0;
  const double points = static_cast<double>(m.points.size());
  for (int r = 0; r < k; ++r) {
    const auto ur = static_cast<std::size_t>(r);
    double sum = 0.0;
    for (std::size_t j = 0; j < m.points.size(); ++j) {
      const double scaled = p.shape_scales[ur] * m.shapes[ur][j];
      sum += std::abs((scaled - t.shapes[ur][j]) / scaled);
    }
    shape += sum / points;
  }
  const double e = 100.0 * (m.weight * shape + (1.0 - m.weight) * freq) / k;
  if (!std::isfinite(e)) return kInf;
  return e;
}

BeamBox table_6_1_box(bool discontinuous, bool with_shapes) {
  // Table 6.1: L, L1, L2 in µm; m/EI in kg/(N·m³); EI ratios; μ_r in µm⁻¹.
  BeamBox b;
  const auto add = [&b](const std::string& name, const std::string& unit, double lo, double hi,
                        double start) {
    b.names.push_back(name);
    b.units.push_back(unit);
    b.lower.push_back(lo);
    b.upper.push_back(hi);
    b.start.push_back(start);
  };
  add("L", "m", 485 * kMicro, 487 * kMicro, 486 * kMicro);
  if (discontinuous) {
    add("L1", "m", 315 * kMicro, 330 * kMicro, 325 * kMicro);
    add("L2", "m", 350 * kMicro, 370 * kMicro, 360 * kMicro);
    add("m1/EI1", "kg/(N·m³)", 5000, 15000, 10000);
    add("m2/EI2", "kg/(N·m³)", 10000, 30000, 20000);
    add("m3/EI3", "kg/(N·m³)", 10000, 30000, 20000);
    add("EI2/EI1", "1", 0.05, 0.5, 0.25);
    add("EI3/EI2", "1", 0.05, 0.5, 0.25);
  } else {
    add("m1/EI1", "kg/(N·m³)", 5000, 15000, 10000);
  }
  if (with_shapes) {
    add("mu1", "1/m", 0.2 / kMicro, 1.0 / kMicro, 0.5 / kMicro);
    add("mu2", "1/m", 5.0 / kMicro, 20.0 / kMicro, 10.0 / kMicro);
    add("mu3", "1/m", 5.0 / kMicro, 20.0 / kMicro, 10.0 / kMicro);
  }
  return b;
}

BeamParameters beam_point(bool discontinuous, bool with_shapes, const std::vector<double>& x) {
  BeamParameters p;
  p.length = x[0];
  std::size_t i = 1;
  if (discontinuous) {
    p.steps = {x[1], x[2]};
    p.mass_over_rigidity = {x[3], x[4], x[5]};
    p.rigidity_ratios = {x[6], x[7]};
    i = 8;
  } else {
    p.mass_over_rigidity = {x[1]};
    i = 2;
  }
  if (with_shapes) p.shape_scales.assign(x.begin() + static_cast<std::ptrdiff_t>(i), x.end());
  return p;
}

BeamFit fit_beam(const BeamMeasurement& m, bool discontinuous, const std::string& method,
                 int max_evals) {
  const std::size_t k = m.frequencies.size();
  if (k == 0) fail("no measured frequencies", "give --frequencies F1,F2,F3 (Hz)");
  for (const double f : m.frequencies) {
    if (!(f > 0.0) || !std::isfinite(f)) fail("the measured frequencies must be positive");
  }
  const bool with_shapes = !m.points.empty();
  if (with_shapes) {
    if (k != 3) fail("Table 6.1 has a shape scale μ_r for three modes; give three frequencies");
    if (m.shapes.size() != k) fail("give one row of shape amplitudes per measured frequency");
    for (const auto& row : m.shapes) {
      if (row.size() != m.points.size()) {
        fail("every mode needs one amplitude per point (" + std::to_string(m.points.size()) + ")");
      }
      for (const double w : row) {
        if (w == 0.0 || !std::isfinite(w)) {
          fail("a shape amplitude is 0 or not finite; (6.19) divides by it",
               "leave out the points at the clamped end and at nodes");
        }
      }
    }
    if (!(m.weight > 0.0 && m.weight < 1.0)) fail("the weight W of (6.19) must be in (0, 1)");
    for (const double x : m.points) {
      if (!(x > 0.0 && x <= 485 * kMicro)) {
        fail("shape points must lie on the beam, 0 < x ≤ 485 µm (Table 6.1's shortest L)");
      }
    }
  }
  const BeamBox box = table_6_1_box(discontinuous, with_shapes);
  OptimizerProblem problem;
  problem.names = box.names;
  problem.lower = box.lower;
  problem.upper = box.upper;
  problem.start = box.start;
  problem.evaluate = [&](const std::vector<double>& x, int /*worker*/) {
    Evaluation e;
    const BeamParameters p = beam_point(discontinuous, with_shapes, x);
    // L1 < L2 < L (the box allows L2 > L only if its bounds overlapped; they do not).
    e.objective = beam_error(p, m);
    e.ok = std::isfinite(e.objective);
    return e;
  };
  OptimizerOptions opt;
  opt.method = method;
  opt.max_evals = max_evals;
  opt.xtol_rel = 1e-10;
  const OptimizerResult r = optimize(problem, opt);
  if (!r.found) fail("no point of the Table 6.1 box gives the measured number of modes");
  BeamFit fit;
  fit.x = r.best_x;
  fit.parameters = beam_point(discontinuous, with_shapes, r.best_x);
  fit.error = r.best_objective;
  fit.frequencies = predict_beam(fit.parameters, static_cast<int>(k), {}).frequencies;
  fit.evaluations = r.evaluations;
  fit.return_code = r.return_code;
  for (const StartOutcome& s : r.starts) {
    if (s.start == 0) fit.algorithm = s.algorithm;
  }
  return fit;
}

}  // namespace piezosim::identify
