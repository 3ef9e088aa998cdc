// trajectory.from_file: a table of samples read from a CSV file, interpolated in time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "blocks/trajectory/trajectory_source.hpp"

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
/// HDF5 input ("file.h5:/path/to/dataset") is not supported yet: it is a ParameterError.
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

  std::vector<double> times_;   // n sample times, s
  std::vector<double> values_;  // n × width, row-major
  int width_ = 1;
  bool linear_ = true;
  std::int64_t segment_ = -1;
};

}  // namespace piezosim::blocks
