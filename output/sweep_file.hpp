// SweepFile: the HDF5 files of a sweep (framework/sweep/sink.hpp's SweepSink): the run files
// (Hdf5Log, as `piezosim run` writes them, plus sweep attributes on their root group) and the
// sweep file (/scenario, /sweep attributes, /summary/<column>, /runs/<index> external links).
// framework/sweep/sweep.hpp describes the layout.
//
// HDF5 is the one library the worker threads share: every HDF5 call made here holds
// hdf5_mutex(); the runs' own Hdf5Log calls (made inside Simulator::run) rely on the library's
// thread safety when it has it (Debian's serial libhdf5 is built with --enable-threadsafe) and
// otherwise hold hdf5_mutex() for the whole logged run (correct, but the logged runs are then
// serialised).
#pragma once

#include <mutex>

#include "framework/sweep/sink.hpp"

namespace piezosim {

/// Every HDF5 call SweepFile makes itself holds this mutex (see the header comment).
std::mutex& hdf5_mutex();
/// Whether the HDF5 library in use was built thread-safe (H5is_library_threadsafe); false when
/// the environment has PIEZOSIM_HDF5_ASSUME_UNSAFE=1 (to test the serialised path).
bool hdf5_is_threadsafe();

class SweepFile final : public SweepSink {
 public:
  void create(const std::string& output) override;
  void before_threads() override;
  void log_run(SweepRunFile& file, const Scenario& sc, Simulator& sim,
               const std::atomic<bool>* interrupt,
               const std::function<void(const RunResult&)>& ran) override;
  void write_summary(const SweepSummary& summary) override;
};

}  // namespace piezosim
