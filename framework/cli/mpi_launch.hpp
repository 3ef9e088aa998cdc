// The CLI's side of MPI, shared by `sweep` and `tune`: whether an MPI launcher started this
// process, and libpiezosim-mpi.so (framework/cli/mpi/mpi_module.hpp), loaded only then, which
// gives the SweepComm over MPI_COMM_WORLD. Built with MPI when CMake found it (PZ_HAVE_MPI).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "framework/sweep/sweep_comm.hpp"

namespace piezosim::cli {

/// World size announced by an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE; PMIX_RANK alone
/// counts as 1), or 0 when not launched by one.
int launcher_world_size();
/// This process's rank as the launcher announces it (0 without one).
int launcher_world_rank();
/// Ranks on this node (to share its cores), 1 when unknown.
int launcher_local_size();
/// The cores of this node divided among its ranks (at least 1).
int threads_per_rank();

/// "yes (Open MPI v4.1.4)" or "no (why)": whether this build can share work between ranks.
std::string mpi_support();

/// The communicator of this process. Without a launcher: empty (one process). Under a launcher
/// that starts more than one process but the module cannot be used: nothing, after rank 0 has
/// printed why and how to fix it (the caller exits with kExitUser); `work` says what every
/// process would repeat ("sweep", "tune"), `without_mpi` how to use the cores without mpirun.
std::optional<std::unique_ptr<SweepComm>> open_launcher_comm(const std::string& work,
                                                             const std::string& without_mpi);

}  // namespace piezosim::cli
