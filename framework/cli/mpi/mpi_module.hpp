// The C interface of libpiezosim-mpi.so, the module that holds piezosim's MPI (mpi_comm.cpp).
//
// `piezosim` loads the module with dlopen only when it was started by an MPI launcher (or for
// `sweep --help`), so an ordinary start does not load OpenMPI's libraries (~2 ms of each start,
// docs/performance.md). The functions are looked up by these names; the version guards against
// a module from another build.
#pragma once

#include "framework/sweep/sweep_comm.hpp"

#define PZ_MPI_MODULE_VERSION 1

extern "C" {
/// PZ_MPI_MODULE_VERSION of the module.
int piezosim_mpi_module_version();
/// The MPI library's name and version (MPI_Get_library_version, allowed before MPI_Init).
/// Writes at most `size` bytes including the terminating zero.
void piezosim_mpi_library(char* text, int size);
/// MPI_Init_thread(FUNNELED) and a SweepComm over MPI_COMM_WORLD; deleting it finalises MPI.
piezosim::SweepComm* piezosim_mpi_open();
}

using PzMpiModuleVersionFn = int (*)();
using PzMpiLibraryFn = void (*)(char*, int);
using PzMpiOpenFn = piezosim::SweepComm* (*)();
