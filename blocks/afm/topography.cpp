// afm.topography: the sample's surface height z(x, y) under the tip (§3.4.5, Fig. 3.16).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "framework/block.hpp"
#include "framework/error.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"
#include "output/hdf5_reader.hpp"

namespace piezosim::blocks {

/// A height map: ny × nx heights (m) at the nodes of an even grid over x_range × y_range —
/// column i at x_lo + i·(x_hi − x_lo)/(nx − 1), row j at y_lo + j·(y_hi − y_lo)/(ny − 1) —
/// interpolated bilinearly between them and held at the nearest edge outside.
class HeightMap {
 public:
  HeightMap() = default;
  HeightMap(std::vector<double> heights, std::size_t rows, std::size_t cols,
            const std::vector<double>& x_range, const std::vector<double>& y_range)
      : z_(std::move(heights)),
        rows_(rows),
        cols_(cols),
        x_lo_(x_range[0]),
        y_lo_(y_range[0]),
        dx_(cols > 1 ? (x_range[1] - x_range[0]) / static_cast<double>(cols - 1) : 1.0),
        dy_(rows > 1 ? (y_range[1] - y_range[0]) / static_cast<double>(rows - 1) : 1.0) {}

  double at(double x, double y) const {
    double i = 0.0;
    double j = 0.0;
    const double fx = cell(x, x_lo_, dx_, cols_, i);
    const double fy = cell(y, y_lo_, dy_, rows_, j);
    const auto c = static_cast<std::size_t>(i);
    const auto r = static_cast<std::size_t>(j);
    const std::size_t c1 = std::min(c + 1, cols_ - 1);
    const std::size_t r1 = std::min(r + 1, rows_ - 1);
    // Bilinear: linear in x along rows r and r1, then linear in y between them.
    const double low = (1.0 - fx) * z_[r * cols_ + c] + fx * z_[r * cols_ + c1];
    const double high = (1.0 - fx) * z_[r1 * cols_ + c] + fx * z_[r1 * cols_ + c1];
    return (1.0 - fy) * low + fy * high;
  }

 private:
  /// The node index below `v` (into `index`) and the fraction of the way to the next one,
  /// clamped to the grid.
  static double cell(double v, double lo, double step, std::size_t nodes, double& index) {
    const double last = static_cast<double>(nodes - 1);
    const double u = std::clamp((v - lo) / step, 0.0, last);
    index = std::min(std::floor(u), std::max(last - 1.0, 0.0));
    return u - index;
  }

  std::vector<double> z_;  // row-major, rows along y
  std::size_t rows_ = 1;
  std::size_t cols_ = 1;
  double x_lo_ = 0.0;
  double y_lo_ = 0.0;
  double dx_ = 1.0;
  double dy_ = 1.0;
};

/// pattern "grating": with u = x·cos(angle) + y·sin(angle) the distance across the lines,
/// z = height where u mod pitch < duty·pitch, else 0 (angle 0: lines along y, z varies with
/// x; a line's rising edge at u = 0). pattern "file": the HeightMap of `file` — a CSV matrix
/// (comma-separated rows, row j at y_j; blank and `#` lines skipped) or an HDF5 dataset written
/// "file.h5:/path/to/dataset" (rows along y), in m. The block is algebraic: z follows x and y
/// at the same instant.
class Topography final : public Block {
 public:
  static BlockDescription description();
  explicit Topography(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  bool grating_;
  double height_ = 0.0;
  double pitch_ = 1.0;
  double duty_ = 0.5;
  double cos_ = 1.0;
  double sin_ = 0.0;
  HeightMap map_;
};

namespace {
constexpr int kX = 0;
constexpr int kY = 1;

const StringParam kPattern =
    Param::string("pattern", "the surface: grating (lines) or file (a height map)")
        .one_of({"grating", "file"})
        .defaults_to(std::string("grating"));
const NumberParam kHeight =
    Param::number("height", "m", "grating: step height of the lines").defaults_to(200e-9);
const NumberParam kPitch =
    Param::number("pitch", "m", "grating: period of the lines (required for a grating)").positive();
const NumberParam kDuty = Param::number("duty", "1", "grating: fraction of a pitch that is raised")
                              .positive()
                              .below(1.0)
                              .defaults_to(0.5);
const NumberParam kAngle =
    Param::number("angle", "rad", "grating: direction; 0 = lines along y (z varies with x)")
        .defaults_to(0.0);
const StringParam kFile = Param::string("file",
                                        "file: a CSV matrix of heights (m, row j at y_j), or an "
                                        "HDF5 dataset as file.h5:/dataset; relative to the "
                                        "scenario's folder")
                              .file_path();
const NumbersParam kXRange =
    Param::numbers("x_range", "m", "file: [lo, hi] spanned by the map's columns").of_length(2);
const NumbersParam kYRange =
    Param::numbers("y_range", "m", "file: [lo, hi] spanned by the map's rows").of_length(2);

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool parse_number(std::string_view field, double& value) {
  const std::string text(trim(field));
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

/// "run.h5:/maps/z" → ("run.h5", "/maps/z"); the path itself when it names no HDF5 dataset.
bool split_hdf5(const std::string& path, std::string& file, std::string& dataset) {
  for (const char* ext : {".h5:", ".hdf5:", ".he5:"}) {
    const auto pos = path.rfind(ext);
    if (pos == std::string::npos) continue;
    const auto colon = pos + std::char_traits<char>::length(ext) - 1;
    file = path.substr(0, colon);
    dataset = path.substr(colon + 1);
    return true;
  }
  return false;
}

struct Matrix {
  std::vector<double> values;
  std::size_t rows = 0;
  std::size_t cols = 0;
};

Matrix read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw kFile.error("cannot open '" + path + "'",
                      "check the path; in a scenario file a relative path is read from the "
                      "scenario's folder, with --set from the current directory");
  }
  Matrix m;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    std::size_t fields = 0;
    std::size_t start = 0;
    while (true) {
      const auto comma = text.find(',', start);
      const std::string_view field =
          text.substr(start, comma == std::string_view::npos ? comma : comma - start);
      double v = 0.0;
      if (!parse_number(field, v)) {
        throw kFile.error(path + ":" + std::to_string(line_no) + ": field " +
                              std::to_string(fields + 1) + " '" + std::string(trim(field)) +
                              "' is not a finite number",
                          "a height map is a matrix of numbers (m), one row per line, "
                          "comma-separated, without a header");
      }
      m.values.push_back(v);
      ++fields;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (m.rows > 0 && fields != m.cols) {
      throw kFile.error(path + ":" + std::to_string(line_no) + ": has " + std::to_string(fields) +
                            " values, the first row " + std::to_string(m.cols),
                        "every row of the height map needs the same number of values");
    }
    m.cols = fields;
    ++m.rows;
  }
  if (m.rows == 0) {
    throw kFile.error(path + ": holds no heights",
                      "write the height map as comma-separated rows of numbers (m)");
  }
  return m;
}

Matrix read_hdf5(const std::string& file, const std::string& dataset) {
  Hdf5Matrix read;
  try {
    read = Hdf5Reader(file).read(dataset);
  } catch (const ParameterError&) {
    throw;
  } catch (const Error& e) {
    throw kFile.error(e.what(), "name a 2-D numeric dataset: file.h5:/path/to/it");
  }
  if (read.rows == 0 || read.cols == 0) {
    throw kFile.error(file + ":" + dataset + " is empty",
                      "the height map needs at least one value");
  }
  for (double v : read.data) {
    if (!std::isfinite(v)) {
      throw kFile.error(file + ":" + dataset + " holds a non-finite height",
                        "replace NaN or inf entries of the map by heights");
    }
  }
  return Matrix{std::move(read.data), read.rows, read.cols};
}

std::vector<double> read_range(const BlockArgs& args, const NumbersParam& param) {
  if (!param.given(args)) {
    throw ParameterError(param.name, "is required with pattern = \"file\"",
                         "give the span the map covers, e.g. " + param.name + " = [0.0, 20e-6]");
  }
  std::vector<double> range = param.read(args);
  if (!(range[0] < range[1])) {
    throw ParameterError(param.name, "must be [lo, hi] with lo < hi", "e.g. [0.0, 20e-6]");
  }
  return range;
}

/// A parameter of the other pattern is a mistake, not something to ignore silently.
void refuse(const BlockArgs& args, const ParamSpec& param, const char* pattern) {
  if (args.params->has(param.name)) {
    throw ParameterError(param.name, std::string("is used only with pattern = \"") + pattern + "\"",
                         std::string("remove it, or set pattern = \"") + pattern + "\"");
  }
}
}  // namespace

BlockDescription Topography::description() {
  return BlockDescription{"afm.topography",
                          "Surface height z(x, y): a grating of lines, or a height map from a "
                          "file interpolated bilinearly."}
      .input("x", 1, "m", "tip position along x (the stage's)")
      .input("y", 1, "m", "tip position along y")
      .output("z", 1, "m", "surface height under the tip")
      .param(kPattern)
      .param(kHeight)
      .param(kPitch)
      .param(kDuty)
      .param(kAngle)
      .param(kFile)
      .param(kXRange)
      .param(kYRange);
}

Topography::Topography(const BlockArgs& args)
    : Block(args), grating_(kPattern.read(args) == "grating") {
  if (grating_) {
    refuse(args, kFile, "file");
    refuse(args, kXRange, "file");
    refuse(args, kYRange, "file");
    if (!kPitch.given(args)) {
      throw kPitch.error("is required with pattern = \"grating\"",
                         "give the period of the lines, e.g. pitch = 5e-6");
    }
    height_ = kHeight.read(args);
    pitch_ = kPitch.read(args);
    duty_ = kDuty.read(args);
    const double angle = kAngle.read(args);
    cos_ = std::cos(angle);
    sin_ = std::sin(angle);
  } else {
    refuse(args, kPitch, "grating");  // (height, duty and angle have defaults: not told apart)
    if (!kFile.given(args)) {
      throw kFile.error("is required with pattern = \"file\"",
                        "name a CSV matrix of heights, or file.h5:/dataset");
    }
    const std::vector<double> x_range = read_range(args, kXRange);
    const std::vector<double> y_range = read_range(args, kYRange);
    const std::string& path = kFile.read(args);
    std::string h5_file;
    std::string dataset;
    Matrix m = split_hdf5(path, h5_file, dataset) ? read_hdf5(h5_file, dataset) : read_csv(path);
    map_ = HeightMap(std::move(m.values), m.rows, m.cols, x_range, y_range);
  }
  set_sample_time(SampleTime::inherited());
}

void Topography::output(const Context& ctx) const {
  (void)ctx;
  const double x = in(kX)[0];
  const double y = in(kY)[0];
  if (grating_) {
    const double u = x * cos_ + y * sin_;
    const double phase = u / pitch_ - std::floor(u / pitch_);  // in [0, 1)
    out(0)[0] = phase < duty_ ? height_ : 0.0;
  } else {
    out(0)[0] = map_.at(x, y);
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Topography);
