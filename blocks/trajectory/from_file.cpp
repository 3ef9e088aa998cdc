// trajectory.from_file: a table of samples read from a CSV file or an HDF5 dataset (a signal of
// a run file), interpolated in time.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "blocks/trajectory/event_time.hpp"
#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"
#include "output/hdf5_reader.hpp"

namespace piezosim::blocks {

/// The CSV has a header row, then one row per sample: time in the first column (s, strictly
/// increasing), one value column per output entry. Blank lines and lines starting with `#`
/// are skipped; fields are separated by commas and may be padded with spaces.
///
/// Every sample time t_i ≥ 0 is a scheduled event (with "hold" the value jumps there, with
/// "linear" the slope dy does); a uniformly spaced table declares one periodic event. The
/// stored segment index s (t_s ≤ t < t_{s+1}) is set by the events, so output() never
/// compares t with the table. Before t_0 and after the last sample the end values are held
/// (dy = 0).
///
/// With `dataset`, `file` is an HDF5 file and the table is that dataset: one row per sample
/// (rank 1: one value; rank 2: a row of values), times from the dimension scale attached to its
/// first dimension — a run file's /signals/<block>/<port> with its /time/<axis>, so a logged or
/// measured signal drives a new run — or from `time_dataset` when it has none.
class FromFileTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit FromFileTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

  /// The table as read (for tests and diagnostics).
  const std::vector<double>& times() const { return times_; }

 private:
  /// s such that t_s ≤ t < t_{s+1} (−1 before t_0), snapping t onto a sample time within
  /// rounding so that an event at t_i always selects segment i.
  std::int64_t segment_at(double t) const;
  /// Fills times_ and values_ from a CSV table; returns the number of value columns.
  std::size_t read_csv(const std::string& path);
  /// The same from an HDF5 dataset and its time axis.
  std::size_t read_hdf5(const std::string& path, const std::string& dataset,
                        const std::string& time_dataset);

  std::vector<double> times_;   // n sample times, s
  std::vector<double> values_;  // n × width, row-major
  int width_ = 1;
  bool linear_ = true;
  std::int64_t segment_ = -1;
};

namespace {

constexpr int kY = 0;
constexpr int kDy = 1;
constexpr int kDdy = 2;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parse_number(std::string_view field, double& value) {
  if (field.empty()) return false;
  const std::string text(field);
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

// The largest CSV table read: rows become events and values held in memory, so a file of
// gigabytes (a log written in the wrong place, a disk image) is refused from its size before
// a byte of it is read.
constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t{1} << 30;  // 1 GiB

/// A field as quoted in a message: at most 40 characters, non-printable bytes as '?' (a binary
/// file's "field" may be megabytes of NULs).
std::string quoted_field(std::string_view field) {
  constexpr std::size_t kShown = 40;
  std::string s(field.substr(0, kShown));
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return "'" + s + (field.size() > kShown ? "…'" : "'");
}

/// "%.17g": a sample time as it was read.
std::string time_text(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

bool is_hdf5_path(const std::string& path) {
  for (const char* ext : {".h5", ".hdf5", ".he5"}) {
    const std::string e(ext);
    const auto pos = path.find(e);
    if (pos == std::string::npos) continue;
    const auto after = pos + e.size();
    if (after == path.size() || path[after] == ':') return true;
  }
  return false;
}

}  // namespace

namespace {
const StringParam kFile =
    Param::string("file",
                  "path of the CSV file (time column first, then values), or of the HDF5 file "
                  "that holds `dataset`; relative to the scenario's folder")
        .file_path()
        .required();
const StringParam kDataset =
    Param::string("dataset",
                  "HDF5 dataset of `file` (e.g. \"/signals/stage/y\"): one row per sample; "
                  "omitted: `file` is CSV");
const StringParam kTimeDataset =
    Param::string("time_dataset",
                  "HDF5 dataset of the sample times, s (omitted: the dimension scale attached "
                  "to the first dimension of `dataset`, a run file's time axis)");
const StringParam kInterpolation =
    Param::string("interpolation", "between samples: linear, or hold (zero order)")
        .one_of({"linear", "hold"})
        .defaults_to(std::string("linear"));
}  // namespace

BlockDescription FromFileTrajectory::description() {
  return describe(
      "trajectory.from_file",
      "Samples from a CSV file (header row, time in column 1) or an HDF5 dataset with its time "
      "axis, interpolated linearly or held.",
      {kInferredWidth, "the value (width = number of value columns)",
       "slope of the current linear segment (0 with hold)", "second time derivative: zero"},
      {kFile, kDataset, kTimeDataset, kInterpolation});
}

FromFileTrajectory::FromFileTrajectory(const BlockArgs& args) : TrajectorySource(args) {
  const std::string& path = kFile.read(args);
  linear_ = kInterpolation.read(args) == "linear";
  std::size_t value_columns = 0;
  if (kDataset.given(args)) {
    value_columns = read_hdf5(path, kDataset.read(args),
                              kTimeDataset.given(args) ? kTimeDataset.read(args) : std::string());
  } else {
    if (kTimeDataset.given(args)) {
      throw ParameterError(kTimeDataset.name, "applies to an HDF5 `dataset` only",
                           "name the dataset, or drop time_dataset for a CSV file");
    }
    if (is_hdf5_path(path)) {
      throw ParameterError(kFile.name, "'" + path + "' is an HDF5 file, but no `dataset` is named",
                           "add dataset = \"/signals/<block>/<port>\" (or the path of any "
                           "numeric dataset)");
    }
    value_columns = read_csv(path);
  }
  width_ = static_cast<int>(value_columns);
  for (int port : {kY, kDy, kDdy}) set_output_width(port, width_);
  set_sample_time(SampleTime::continuous());

  // Events at every sample time t_i ≥ 0; one periodic event when they are evenly spaced.
  std::vector<Rational> instants;
  for (double t : times_) {
    if (t >= 0.0) instants.push_back(event_time(t));
  }
  bool uniform = instants.size() >= 3;
  std::optional<Rational> step;
  if (uniform) {
    step = rational_sub(instants[1], instants[0]);
    uniform = step.has_value() && !step->is_zero();
  }
  for (std::size_t i = 2; uniform && i < instants.size(); ++i) {
    const auto d = rational_sub(instants[i], instants[i - 1]);
    uniform = d.has_value() && *d == *step;
  }
  if (uniform) {
    // Exactly the table's samples: the event ends with the last row, not at t_end.
    declare_time_event({instants.front(), *step, static_cast<std::int64_t>(instants.size())});
  } else {
    for (const Rational& r : instants) declare_time_event({r, Rational{0, 1}});
  }
}

std::size_t FromFileTrajectory::read_csv(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw kFile.error("'" + path + "' is not a regular file (a folder?)",
                      "name the CSV file itself");
  }
  const std::uintmax_t bytes = ec ? 0 : std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxCsvBytes) {
    char size[64];
    std::snprintf(size, sizeof size, "%.1f GiB (%ju bytes)",
                  static_cast<double>(bytes) / static_cast<double>(std::uintmax_t{1} << 30), bytes);
    throw kFile.error("'" + path + "' is " + size + "; a CSV table is read whole, at most " +
                          std::to_string(kMaxCsvBytes >> 30) + " GiB",
                      "resample the table to the rate the run needs, or store it as an HDF5 "
                      "dataset and name it with `dataset`");
  }
  std::ifstream in(path);
  if (!in) {
    throw kFile.error(
        "cannot open '" + path + "'",
        "check the path; in a scenario file a relative path is read from the scenario's folder, "
        "with --set from the current directory");
  }
  const auto fail = [&](std::size_t line, const std::string& what, const std::string& hint) {
    throw kFile.error(path + ":" + std::to_string(line) + ": " + what, hint);
  };

  std::string line;
  std::size_t line_no = 0;
  std::size_t columns = 0;  // from the header
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(text);
    if (columns == 0) {
      double probe = 0.0;
      if (parse_number(fields.front(), probe)) {
        fail(line_no, "the first row is numeric, but the file must start with a header row",
             "add a header such as `t,y`");
      }
      if (fields.size() < 2) {
        fail(line_no, "the header has one column; need time and at least one value column",
             "write e.g. `t,y` and two numbers per row");
      }
      columns = fields.size();
      continue;
    }
    if (fields.size() != columns) {
      fail(line_no,
           "has " + std::to_string(fields.size()) + " fields, the header has " +
               std::to_string(columns),
           "give every row a time and one value per value column");
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double v = 0.0;
      if (!parse_number(fields[c], v)) {
        fail(line_no,
             "column " + std::to_string(c + 1) + ": " + quoted_field(fields[c]) +
                 " is not a finite number",
             fields[c].empty() ? "the row ends early (a truncated file?)" : "");
      }
      if (c == 0) {
        if (!times_.empty() && !(v > times_.back())) {
          fail(line_no,
               "time " + std::string(fields[c]) + " does not increase (" +
                   (v == times_.back() ? "it repeats the previous row's)"
                                       : "the previous row's is " + time_text(times_.back()) + ")"),
               "sample times must be strictly increasing");
        }
        times_.push_back(v);
      } else {
        values_.push_back(v);
      }
    }
  }
  if (columns == 0) fail(line_no, "the file is empty", "write a header row and data rows");
  if (times_.empty()) fail(line_no, "the file has a header but no data rows", "add data rows");
  return columns - 1;
}

std::size_t FromFileTrajectory::read_hdf5(const std::string& path, const std::string& dataset,
                                          const std::string& time_dataset) {
  const std::string where = path + ":" + dataset;
  try {
    const Hdf5Reader file(path);
    const Hdf5Matrix values = file.read(dataset);
    std::string times_at = time_dataset;
    if (times_at.empty()) {
      times_at = file.dimension_scale(dataset, 0);
      if (times_at.empty()) {
        throw ParameterError(kTimeDataset.name,
                             "'" + where + "' has no time axis attached to its first dimension",
                             "name the dataset of its sample times with time_dataset");
      }
    }
    const Hdf5Matrix times = file.read(times_at);
    if (times.cols != 1 || times.rows != values.rows) {
      throw ParameterError(kDataset.name,
                           "'" + where + "' has " + std::to_string(values.rows) +
                               " rows, its time axis " + times_at + " " +
                               std::to_string(times.rows * times.cols) + " values",
                           "the time axis needs one time per row");
    }
    if (values.rows == 0) {
      throw ParameterError(kDataset.name, "'" + where + "' holds no samples",
                           "a run that logged nothing cannot drive another");
    }
    for (std::size_t i = 0; i < times.rows; ++i) {
      const double t = times.data[i];
      if (!std::isfinite(t) || (i > 0 && !(t > times.data[i - 1]))) {
        throw ParameterError(
            kTimeDataset.name,
            times_at + "[" + std::to_string(i) + "] = " + time_text(t) +
                (std::isfinite(t) ? " does not increase strictly (row " + std::to_string(i - 1) +
                                        ": " + time_text(times.data[i - 1]) + ")"
                                  : " is not finite"),
            "sample times must be finite and strictly increasing");
      }
    }
    for (std::size_t i = 0; i < values.data.size(); ++i) {
      if (!std::isfinite(values.data[i])) {
        throw ParameterError(kDataset.name,
                             "'" + where + "' row " + std::to_string(i / values.cols) +
                                 " is not finite (a run that failed there?)",
                             "cut the table before the first NaN, or log a shorter window");
      }
    }
    times_ = times.data;
    values_ = values.data;
    return values.cols;
  } catch (const ParameterError&) {
    throw;
  } catch (const Error& e) {
    throw ParameterError(kDataset.name, e.what(),
                         "check the file and the dataset path (h5ls -r FILE lists them)");
  }
}

std::int64_t FromFileTrajectory::segment_at(double t) const {
  const auto it = std::lower_bound(times_.begin(), times_.end(), t);
  auto i = static_cast<std::int64_t>(it - times_.begin());  // first t_i ≥ t
  const double tol = 1e-12 * std::max(1.0, std::abs(t));
  if (it != times_.end() && *it - t <= tol) return i;  // t is t_i (up to rounding)
  return i - 1;
}

void FromFileTrajectory::initialize(double* x0) {
  (void)x0;
  segment_ = segment_at(0.0);
}

void FromFileTrajectory::output(const Context& ctx) const {
  const auto n = static_cast<std::int64_t>(times_.size());
  const auto w = static_cast<std::size_t>(width_);
  double* y = out(kY);
  double* dy = out(kDy);
  std::fill_n(out(kDdy), w, 0.0);
  if (segment_ < 0 || segment_ >= n - 1 || !linear_) {
    const std::int64_t row = std::clamp<std::int64_t>(segment_, 0, n - 1);
    std::copy_n(values_.begin() + row * width_, w, y);
    std::fill_n(dy, w, 0.0);
    return;
  }
  const auto s = static_cast<std::size_t>(segment_);
  const double dt = times_[s + 1] - times_[s];
  const double tau = ctx.t - times_[s];
  const double* a = values_.data() + s * w;
  const double* b = a + w;
  for (std::size_t j = 0; j < w; ++j) {
    const double slope = (b[j] - a[j]) / dt;
    y[j] = a[j] + slope * tau;
    dy[j] = slope;
  }
}

void FromFileTrajectory::on_time_event(const Context& ctx) { segment_ = segment_at(ctx.t); }

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::FromFileTrajectory);
