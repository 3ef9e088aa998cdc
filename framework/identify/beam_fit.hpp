// `piezosim identify beam` (issues 14 and 17): the segment lengths and property ratios of a
// stepped cantilever (plant.stepped_beam's ratio form, Table 6.1) fitted to measured natural
// frequencies and mode-shape points with the weighted error (6.19), by a global method of the
// optimiser layer bounded as Table 6.1 bounds them, then a local polish.
#pragma once

#include <string>
#include <vector>

namespace piezosim::identify {

/// What was measured: K natural frequencies and, optionally, the amplitudes of the K modes at
/// P points along the beam.
struct BeamMeasurement {
  std::vector<double> frequencies;          ///< f_r^E, Hz (K)
  std::vector<double> points;               ///< x_j from the clamped end, m (P; may be empty)
  std::vector<std::vector<double>> shapes;  ///< w_max^(r)E(x_j): K rows of P values
  double weight = 0.5;                      ///< W of (6.19), 0 < W < 1 (frequencies only: unused)
};

/// A point of the search, Table 6.1's variables. The uniform model has one segment (lengths
/// {L}); the discontinuous one three (L1, L2 − L1, L − L2).
struct BeamParameters {
  double length = 0.0;                     ///< L, m
  std::vector<double> steps;               ///< L1, L2 (m), discontinuous model
  std::vector<double> mass_over_rigidity;  ///< m_n/(EI)_n, kg/(N·m³)
  std::vector<double> rigidity_ratios;     ///< (EI)_{n+1}/(EI)_n
  std::vector<double> shape_scales;        ///< μ_r, 1/m (one per mode, with shapes)
};

/// The frequencies f_r^T (Hz) and the shapes φ^(r)T(x_j) of `p`, clamped-free. The shapes are
/// normalised to φ(L) = 1 (the tip), so that μ_r·w^E is dimensionless with w^E in m and μ_r in
/// 1/m — Table 6.1 gives μ in µm⁻¹ for amplitudes in µm. The frequencies depend only on the
/// ratios (EI_1 = 1 N·m² is the reference). Empty when the model cannot be built.
struct BeamPrediction {
  std::vector<double> frequencies;
  std::vector<std::vector<double>> shapes;
};
BeamPrediction predict_beam(const BeamParameters& p, int modes, const std::vector<double>& points);

/// Eq. (6.19), %: E = (1/K)·{W Σ_r (1/P) Σ_j |(μ_r w_j − φ_j)/(μ_r w_j)| + (1 − W) Σ_r |Δω_r/ω_r|}
/// ·100. Without shapes only the frequency sum counts, with weight 1 (E is then the mean
/// relative frequency error in %). +inf when the model cannot be built.
double beam_error(const BeamParameters& p, const BeamMeasurement& m);

/// Table 6.1's bounds (lower, upper) and initial values, in SI, of the uniform or the
/// discontinuous model; μ_r's only with shapes.
struct BeamBox {
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> start;
};
BeamBox table_6_1_box(bool discontinuous, bool with_shapes);
/// The parameters of a point of the box's variables (in the box's order).
BeamParameters beam_point(bool discontinuous, bool with_shapes, const std::vector<double>& x);

struct BeamFit {
  BeamParameters parameters;
  std::vector<double> x;            ///< in the box's order
  double error = 0.0;               ///< E of (6.19), %
  std::vector<double> frequencies;  ///< of the fitted model, Hz
  int evaluations = 0;
  std::string algorithm;
  std::string return_code;
};

/// The global method of the layer (`method`, default "global": CRS2, then the local polish)
/// over the Table 6.1 box. @throws UserError for a measurement that does not fit the model
/// (no frequencies, sizes that disagree, W outside (0, 1), points outside the beam).
BeamFit fit_beam(const BeamMeasurement& m, bool discontinuous, const std::string& method,
                 int max_evals);

}  // namespace piezosim::identify
