// SweepComm: how the runs of a sweep are shared between processes (framework/sweep/sweep.hpp).
// Header-only and free of the rest of piezosim, so that the MPI module (framework/cli/mpi/)
// implements it without linking the library.
#pragma once

#include <string>
#include <vector>

namespace piezosim {

/// How the runs are shared between processes. The default is one process; the CLI implements
/// it with MPI in a module it loads only under an MPI launcher (framework/cli/mpi/), so neither
/// the core library nor a plain `piezosim` process depends on MPI.
class SweepComm {
 public:
  virtual ~SweepComm() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  virtual void barrier() {}
  /// Rank 0 gets every rank's `blob` in rank order; the others get an empty vector.
  virtual std::vector<std::string> gather(const std::string& blob) { return {blob}; }
  /// Every rank gets rank 0's `value`.
  virtual int broadcast(int value) { return value; }
};

}  // namespace piezosim
