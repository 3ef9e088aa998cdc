// The launcher's environment and libpiezosim-mpi.so; see mpi_launch.hpp.
#include "framework/cli/mpi_launch.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "framework/cli/mpi/mpi_module.hpp"

namespace piezosim::cli {

namespace {

#ifdef PZ_HAVE_MPI
/// libpiezosim-mpi.so, looked for beside the executable (the build tree) and in the installed
/// library folder. It stays loaded to the end of the process: MPI registers exit handlers.
class MpiModule {
 public:
  MpiModule() {
    const std::string exe_dir = executable_dir();
    std::string tried;
    const std::string installed = exe_dir + "/../" PZ_INSTALL_LIBDIR "/piezosim/libpiezosim-mpi.so";
    for (const std::string& path : {exe_dir + "/libpiezosim-mpi.so", installed}) {
      handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle_ != nullptr) break;
      const char* err = ::dlerror();
      tried += "\n    " + (err != nullptr ? std::string(err) : path);
    }
    if (handle_ == nullptr) {
      why_ = "cannot load libpiezosim-mpi.so:" + tried;
      return;
    }
    const auto version =
        reinterpret_cast<PzMpiModuleVersionFn>(::dlsym(handle_, "piezosim_mpi_module_version"));
    library_ = reinterpret_cast<PzMpiLibraryFn>(::dlsym(handle_, "piezosim_mpi_library"));
    open_ = reinterpret_cast<PzMpiOpenFn>(::dlsym(handle_, "piezosim_mpi_open"));
    if (version == nullptr || library_ == nullptr || open_ == nullptr) {
      why_ = "libpiezosim-mpi.so lacks the piezosim_mpi_* functions";
    } else if (version() != PZ_MPI_MODULE_VERSION) {
      why_ = "libpiezosim-mpi.so is from another piezosim build (module version " +
             std::to_string(version()) + ", expected " + std::to_string(PZ_MPI_MODULE_VERSION) +
             ")";
    }
    if (!why_.empty()) open_ = nullptr;
  }

  bool usable() const { return open_ != nullptr; }
  /// Why the module cannot be used (empty when it can).
  const std::string& why() const { return why_; }
  std::string library() const {
    std::array<char, 512> text{};
    library_(text.data(), static_cast<int>(text.size()));
    return text.data();
  }
  std::unique_ptr<SweepComm> open() const { return std::unique_ptr<SweepComm>(open_()); }

 private:
  static std::string executable_dir() {
    std::array<char, 4096> path{};
    const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size() - 1);
    if (n <= 0) return ".";
    std::string p(path.data(), static_cast<std::size_t>(n));
    const auto slash = p.rfind('/');
    return slash == std::string::npos ? "." : p.substr(0, slash);
  }

  void* handle_ = nullptr;
  PzMpiLibraryFn library_ = nullptr;
  PzMpiOpenFn open_ = nullptr;
  std::string why_;
};
#endif

}  // namespace

int launcher_world_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(var)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  if (std::getenv("PMIX_RANK") != nullptr) return 1;
  return 0;
}

int launcher_world_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v);
  }
  return 0;
}

int launcher_local_size() {
  for (const char* var : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "PMI_LOCAL_SIZE"}) {
    if (const char* v = std::getenv(var)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  return 1;
}

int threads_per_rank() {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1, static_cast<int>(hw) / launcher_local_size());
}

std::string mpi_support() {
#ifdef PZ_HAVE_MPI
  const MpiModule module;
  return module.usable() ? "yes (" + module.library() + ")" : "no (" + module.why() + ")";
#else
  return "no (rebuild with OpenMPI to share runs between ranks)";
#endif
}

std::optional<std::unique_ptr<SweepComm>> open_launcher_comm(const std::string& work,
                                                             const std::string& without_mpi) {
  const int world = launcher_world_size();
  const auto unavailable = [&](const std::string& why) {
    if (launcher_world_rank() == 0) {
      std::cerr << "piezosim: error: under mpirun, every one of the " << world
                << " processes would run the whole " << work << ": " << why
                << "\n"
                   "  hint: install OpenMPI (apt-get install libopenmpi-dev openmpi-bin), then "
                   "reconfigure and rebuild (cmake --preset release && cmake --build --preset "
                   "release); `piezosim sweep --help` then says \"MPI: yes\". "
                << without_mpi << "\n";
    }
    return std::nullopt;
  };
#ifdef PZ_HAVE_MPI
  if (world > 0) {
    const MpiModule module;
    if (module.usable()) return module.open();
    if (world > 1) return unavailable(module.why());
  }
#else
  if (world > 1) return unavailable("this piezosim was built without MPI");
#endif
  return std::unique_ptr<SweepComm>();
}

}  // namespace piezosim::cli
