// The HDF5 run file: /scenario, /signals/<block>/<port> with their /time/<axis> scales (linked
// into each block group too, and a /signals/width_<n> dimension: the netCDF-4 data model), /meta
// and /metrics, laid out as docs/postprocessing.md ("The HDF5 layout") states — the one
// statement of the layout, which tests/output/python/test_layout_doc.py checks against a run.
//
// Crash safety: datasets are created up front, then the file is switched to SWMR write mode;
// full chunks are written as they fill and the file is flushed at most kFlushInterval apart, so
// a killed process leaves a file readable up to its last flush.
// close() reopens the file normally to add /meta, /metrics and /images.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/image_sink.hpp"
#include "framework/log_sink.hpp"
#include "output/hdf5_handle.hpp"

namespace piezosim {

struct LogSpec;

class Hdf5Log final : public LogSink, public ImageSink {
 public:
  /// When the file takes its name `path` (piezosim run: kAtFirstRow).
  enum class Naming {
    kAtOnce,  ///< created as `path`, replacing a file of that name at once
    /// Created as `path` + ".partial" in the same folder and renamed to `path` (replacing a file
    /// of that name) when the first row is appended or at close(): a run that fails before its
    /// first row (discard(), or the destructor) leaves an existing `path` untouched.
    kAtFirstRow,
  };
  /// Creates (truncates) `path` (or its temporary, see Naming) and writes /scenario.
  /// @throws Error when it cannot.
  Hdf5Log(const std::string& path, const std::string& scenario_text,
          Naming naming = Naming::kAtOnce);
  ~Hdf5Log() override;  ///< closes if still open, with /meta status = "incomplete" (never throws)
  Hdf5Log(const Hdf5Log&) = delete;
  Hdf5Log& operator=(const Hdf5Log&) = delete;

  /// Compresses every dataset with the shuffle filter and gzip at `gzip_level` (1–9; 0, the
  /// default, writes them uncompressed and fastest). Before begin() only. HDF5 records the
  /// filters in each dataset, so readers (h5py, h5dump) need nothing to read it.
  void set_compression(int gzip_level);
  /// What the scenario's [log] asks of the file beyond its signals: the compression and the
  /// links of logged exposed subsystem outputs. `piezosim run` and every run of a sweep call it.
  void configure(const LogSpec& spec);
  /// Declares /time/<name>; returns its index. Before begin() only.
  int add_time_axis(const std::string& name) override;
  /// Declares /signals/<block>/<port>; returns its index. Before begin() only.
  int add_signal(const LoggedSignal& signal) override;
  /// Names the signal /signals/<block>/<port> (declared by add_signal(), before or after) also
  /// /signals/<alias_block>/<alias_port>: a subsystem's exposed output under the subsystem's
  /// name (Scenario's LogSpec::aliases). A hard link to the one dataset: no copy, nothing per
  /// row. With `keep_own_name` false the dataset is under the alias only. Before begin() only.
  void add_signal_alias(const std::string& block, const std::string& port,
                        const std::string& alias_block, const std::string& alias_port,
                        bool keep_own_name);
  /// Attribute `plot` of /signals/<block> (the group is created if no signal of it is logged).
  void add_plotted_block(const std::string& block, const std::string& plot) override;
  /// Creates every dataset, attaches scales, enters SWMR mode.
  void begin() override;
  /// Keeps an image for /images/<block>/, written when the file is closed (by close() or, for a
  /// run that stopped early without one, the destructor). The engine passes on the images the
  /// blocks report (framework/image_sink.hpp).
  void image(const ImageValue& image) override { images_.push_back(image); }

  /// Appends one time value to an axis. Every signal on the axis must get exactly one row per
  /// time value.
  void append_time(int axis, double t) { axes_[axis].buffer.push_back(t); }
  /// Appends one row (`width` values) to a signal.
  void append_row(int signal, const double* values) { append_to(signals_[signal], values); }
  /// After begin(): one row of axis `axis` and of each of its signals, as append_time() and an
  /// append_row() per signal do, without looking anything up: `values[k]` is the row of the
  /// axis' k-th signal in the order add_signal() declared them (axis_signals()).
  void append_axis_row(int axis, double t, const double* const* values) override {
    Axis& a = axes_[axis];
    a.buffer.push_back(t);
    Signal* const* members = a.members.data();
    const std::size_t count = a.members.size();
    for (std::size_t k = 0; k < count; ++k) append_to(*members[k], values[k]);
  }
  /// The signals of axis `axis` (add_signal()'s indices), in declaration order.
  const std::vector<int>& axis_signals(int axis) const { return axes_[axis].signal_ids; }

  /// Call after the rows of one instant are appended: when a buffer holds a chunk, writes the
  /// buffers, and flushes the file if the last flush is kFlushInterval old (a fast run writes
  /// many chunks per flush, a slow one flushes each chunk).
  void flush_if_full() override {
    if (!named_) [[unlikely]]
      name_at_first_row();
    for (const auto& a : axes_) {
      if (a.buffer.size() >= kChunkRows) {
        write_full();
        return;
      }
    }
  }
  /// Writes buffered rows to the file and flushes it. @throws Error if a signal's row count
  /// differs from its time axis'.
  void flush() override;
  /// Flushes, then reopens to write /meta attributes and /metrics. /meta gets status = "complete"
  /// unless `meta` has its own "status". Rows of an instant that did not reach every signal of its
  /// axis (one interrupted instant) are dropped. Calls after the first do nothing.
  void close(const std::map<std::string, MetaValue>& meta,
             const std::vector<MetricValue>& metrics) override;

  /// Naming::kAtFirstRow, before the first row: closes the file and removes it, so that `path`
  /// stays as it was (a run that failed or was interrupted before logging anything). Otherwise
  /// the same as close() with /meta status "incomplete". Calls after close() do nothing.
  void discard();

  const std::string& path() const { return path_; }
  /// Where the file is now: path(), or its temporary name until it is renamed (Naming).
  const std::string& file_path() const { return file_path_; }
  /// Rows per chunk and per write.
  static constexpr std::size_t kChunkRows = 4096;
  /// Longest wall time between flushes while rows are being written, s: what a SWMR reader
  /// (or a killed run's file) may lag behind.
  static constexpr double kFlushInterval = 0.25;

 private:
  struct Signal {
    LoggedSignal info;
    H5Id dataset;  ///< /signals/<block>/<port>; open from begin() until close
    std::uint64_t rows_written = 0;
    std::vector<double> buffer;
  };
  struct Axis {
    std::string name;
    H5Id dataset;  ///< /time/<name>; open from begin() until close
    std::uint64_t rows_written = 0;
    std::vector<double> buffer;
    std::vector<int> signal_ids;   ///< its signals, in declaration order
    std::vector<Signal*> members;  ///< the same, from begin() (signals_ no longer grows)
  };

  static void append_to(Signal& s, const double* values) {
    if (s.info.width == 1) {
      s.buffer.push_back(*values);  // the common case, without insert()'s range logic
    } else {
      s.buffer.insert(s.buffer.end(), values, values + s.info.width);
    }
  }

  /// The (block, port) names of a signal's dataset: its own unless an alias replaces it, then
  /// its aliases (add_signal_alias()).
  std::vector<std::pair<std::string, std::string>> names_of(const LoggedSignal& info) const;
  /// begin() without its state checks (close() uses it for a log that was never begun).
  void create_layout();
  /// Drops the rows of one instant that did not reach every dataset of its axis (an exception
  /// between append_time() and the last append_row()), so that close() can still succeed.
  void drop_partial_instant();
  /// Extends every dataset by its buffered rows and writes them (no H5Fflush).
  void write_buffers();
  /// flush_if_full()'s slow path.
  void write_full();
  /// Naming::kAtFirstRow: renames the file to path_ once a row is buffered.
  void name_at_first_row();
  /// Renames the temporary file to path_ (Naming::kAtFirstRow). @throws Error when it cannot.
  void take_name();
  /// Shared by close() and the destructor: flush, close, reopen, /meta and /metrics.
  void finish(const std::map<std::string, MetaValue>& meta, const std::vector<MetricValue>& metrics,
              bool make_layout);

  std::string path_;
  std::string file_path_;  ///< path_, or path_ + ".partial" until named_ (Naming::kAtFirstRow)
  bool named_ = true;      ///< the file is at path_
  std::string scenario_text_;
  H5Id file_;           // declared before axes_/signals_, so it is destroyed after their datasets
  int gzip_level_ = 0;  ///< set_compression(); 0 = none
  bool begun_ = false;
  bool closed_ = false;
  double last_flush_ = 0.0;  ///< steady-clock seconds
  std::vector<Axis> axes_;
  std::vector<Signal> signals_;
  std::map<std::string, std::string> plotted_blocks_;  ///< block → BlockDescription::plot
  struct Alias {
    std::string block, port, alias_block, alias_port;
    bool keep_own_name = true;
  };
  std::vector<Alias> aliases_;
  std::vector<ImageValue> images_;
};

}  // namespace piezosim
