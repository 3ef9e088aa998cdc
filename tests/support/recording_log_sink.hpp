// A LogSink (framework/log_sink.hpp) that keeps everything in memory: the axes and signals the
// engine declares, the rows it appends, and the caller's /meta and metrics. For engine tests
// that need no HDF5 file.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/log_sink.hpp"

namespace piezosim::testing {

class RecordingLogSink final : public LogSink {
 public:
  struct Axis {
    std::string name;
    std::vector<double> times;  ///< s
    std::vector<int> signals;   ///< indices in signals(), in declaration order
  };
  struct Signal {
    LoggedSignal info;
    std::vector<double> values;  ///< rows × width, row-major
  };

  int add_time_axis(const std::string& name) override {
    if (begun_) throw std::logic_error("add_time_axis after begin");
    axes_.push_back(Axis{name, {}, {}});
    return static_cast<int>(axes_.size()) - 1;
  }
  int add_signal(const LoggedSignal& signal) override {
    if (begun_) throw std::logic_error("add_signal after begin");
    signals_.push_back(Signal{signal, {}});
    const int index = static_cast<int>(signals_.size()) - 1;
    axes_.at(static_cast<std::size_t>(signal.time_axis)).signals.push_back(index);
    return index;
  }
  void begin() override { begun_ = true; }
  void append_axis_row(int axis, double t, const double* const* values) override {
    if (!begun_) throw std::logic_error("append_axis_row before begin");
    Axis& a = axes_.at(static_cast<std::size_t>(axis));
    a.times.push_back(t);
    for (std::size_t k = 0; k < a.signals.size(); ++k) {
      Signal& s = signals_[static_cast<std::size_t>(a.signals[k])];
      s.values.insert(s.values.end(), values[k], values[k] + s.info.width);
    }
  }
  void flush_if_full() override { ++flush_if_full_calls_; }
  void flush() override {}
  void close(const std::map<std::string, MetaValue>& meta,
             const std::vector<MetricValue>& metrics) override {
    if (closed_) return;
    closed_ = true;
    meta_ = meta;
    metrics_ = metrics;
  }

  bool begun() const { return begun_; }
  bool closed() const { return closed_; }
  long flush_if_full_calls() const { return flush_if_full_calls_; }
  const std::vector<Axis>& axes() const { return axes_; }
  const std::vector<Signal>& signals() const { return signals_; }
  /// The signal logged as block.port. @throws std::out_of_range when there is none.
  const Signal& signal(const std::string& block, const std::string& port) const {
    for (const Signal& s : signals_) {
      if (s.info.block == block && s.info.port == port) return s;
    }
    throw std::out_of_range("no logged signal " + block + "." + port);
  }
  /// The time axis a signal is logged on.
  const Axis& axis_of(const Signal& s) const {
    return axes_.at(static_cast<std::size_t>(s.info.time_axis));
  }
  const std::map<std::string, MetaValue>& meta() const { return meta_; }
  const std::vector<MetricValue>& metrics() const { return metrics_; }

 private:
  bool begun_ = false;
  bool closed_ = false;
  long flush_if_full_calls_ = 0;
  std::vector<Axis> axes_;
  std::vector<Signal> signals_;
  std::map<std::string, MetaValue> meta_;
  std::vector<MetricValue> metrics_;
};

}  // namespace piezosim::testing
