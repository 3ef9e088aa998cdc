// Where a run's log goes: the calls the engine (framework/engine.hpp) makes on a log, and the
// caller's /meta and /metrics at the end. output/hdf5_log.hpp writes them to an HDF5 file;
// tests/support/recording_log_sink.hpp keeps them in memory.
//
// A leaf: the standard library only, so that output/ implements it without including the rest
// of framework/.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace piezosim {

struct LoggedSignal {
  std::string block;
  std::string port;
  std::string block_type;
  std::string unit;
  int width = 1;
  double sample_period = 0.0;  ///< s; 0 continuous, -1 every solver step
  int time_axis = 0;           ///< index returned by add_time_axis()
};

/// A value stored in /meta: a number, an integer or a string.
struct MetaValue {
  enum class Kind { kNumber, kInteger, kString } kind = Kind::kString;
  double number = 0;
  std::int64_t integer = 0;
  std::string text;
  static MetaValue of(double v) {
    MetaValue m;
    m.kind = Kind::kNumber;
    m.number = v;
    return m;
  }
  static MetaValue of(std::int64_t v) {
    MetaValue m;
    m.kind = Kind::kInteger;
    m.integer = v;
    return m;
  }
  static MetaValue of(std::string v) {
    MetaValue m;
    m.kind = Kind::kString;
    m.text = std::move(v);
    return m;
  }
};

struct MetricValue {
  std::string block;
  std::string name;
  double value = 0;
  std::string unit;
};

/// The engine declares every time axis and signal, calls begin(), then appends one row per
/// axis per log time and calls flush_if_full() after the rows of an instant; the caller ends
/// with close().
class LogSink {
 public:
  virtual ~LogSink() = default;

  /// Declares a time axis; returns its index. Before begin() only.
  virtual int add_time_axis(const std::string& name) = 0;
  /// Declares a signal on `signal.time_axis`; returns its index. Before begin() only.
  virtual int add_signal(const LoggedSignal& signal) = 0;
  /// Declares that block `block` asks piezosim.plot for figure `plot` (its
  /// BlockDescription::plot), whether or not any of its outputs is logged: a tracking-error
  /// block's figure is drawn from the signals it compares. Before begin() only; sinks that
  /// draw nothing ignore it.
  virtual void add_plotted_block(const std::string& block, const std::string& plot) {
    (void)block;
    (void)plot;
  }
  /// Every axis and signal is declared.
  virtual void begin() = 0;
  /// One row of axis `axis` at t (s) and of each of its signals: `values[k]` is the row
  /// (`width` values) of the axis' k-th signal, in the order add_signal() declared them.
  virtual void append_axis_row(int axis, double t, const double* const* values) = 0;
  /// After the rows of one instant: a chance to write what is buffered.
  virtual void flush_if_full() = 0;
  /// Writes everything appended so far.
  virtual void flush() = 0;
  /// Ends the log with the run's /meta values and metrics. Calls after the first do nothing.
  virtual void close(const std::map<std::string, MetaValue>& meta,
                     const std::vector<MetricValue>& metrics) = 0;

 protected:
  LogSink() = default;
  LogSink(const LogSink&) = default;
  LogSink& operator=(const LogSink&) = default;
};

}  // namespace piezosim
