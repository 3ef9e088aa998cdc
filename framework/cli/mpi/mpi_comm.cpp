// libpiezosim-mpi.so: SweepComm over MPI_COMM_WORLD (mpi_module.hpp says why it is a module).
// Only the main thread calls MPI (MPI_THREAD_FUNNELED).
#define OMPI_SKIP_MPICXX 1  // the C API only: no deprecated C++ bindings to link
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "framework/cli/exit_codes.hpp"
#include "framework/cli/mpi/mpi_module.hpp"

namespace {

using piezosim::cli::kExitRun;

class MpiComm final : public piezosim::SweepComm {
 public:
  MpiComm() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override { MPI_Finalize(); }
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void barrier() override { MPI_Barrier(MPI_COMM_WORLD); }
  std::vector<std::string> gather(const std::string& blob) override {
    if (blob.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      std::fprintf(stderr, "piezosim: error: rank %d has more than 2 GiB of run records\n", rank_);
      MPI_Abort(MPI_COMM_WORLD, kExitRun);
    }
    const int mine = static_cast<int>(blob.size());
    std::vector<int> sizes(static_cast<std::size_t>(size_));
    MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(size_), 0);
    std::string all;
    if (rank_ == 0) {
      long long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
        total += sizes[static_cast<std::size_t>(r)];
      }
      if (total > std::numeric_limits<int>::max()) {
        std::fprintf(stderr, "piezosim: error: more than 2 GiB of run records\n");
        MPI_Abort(MPI_COMM_WORLD, kExitRun);
      }
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(blob.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0) {
      for (int r = 0; r < size_; ++r) {
        out.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                 static_cast<std::size_t>(sizes[static_cast<std::size_t>(r)])));
      }
    }
    return out;
  }
  int broadcast(int value) override {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
  }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

extern "C" int piezosim_mpi_module_version() { return PZ_MPI_MODULE_VERSION; }

extern "C" void piezosim_mpi_library(char* text, int size) {
  if (size <= 0) return;
  char version[MPI_MAX_LIBRARY_VERSION_STRING] = {0};
  int len = 0;
  MPI_Get_library_version(version, &len);
  std::string v(version, static_cast<std::size_t>(std::max(0, len)));
  const auto nl = v.find_first_of(",\n");
  if (nl != std::string::npos) v = v.substr(0, nl);
  const std::size_t n = std::min(v.size(), static_cast<std::size_t>(size - 1));
  std::memcpy(text, v.data(), n);
  text[n] = '\0';
}

extern "C" piezosim::SweepComm* piezosim_mpi_open() { return new MpiComm(); }
