// Soak (a program, not a test; issue #15): the quickstart (scenarios/quickstart.toml, 20 kHz
// DAQ and PID) run for many simulated hours in one process with its HDF5 log, to show that
//   - memory stays flat: the resident set size is printed at every simulated hour;
//   - the file is valid at the end: every row there, time strictly increasing at the log period,
//     every logged value finite, /meta status "complete";
//   - and what the throughput is (instants and logged rows per wall second).
//
//   soak [hours=24] [log_period_s=50e-6 | none] [out=/tmp/piezosim_soak.h5]
//
// `none` runs without a log (no file, no sink): the resident set's growth is then the engine's
// alone, to set against a logged run's.
//
// SIGINT or SIGTERM stop it early as they stop `piezosim run`: the file is closed and checked
// for the rows logged until then.
//
// The file of a full-rate log is 32 bytes per row (time and three signals): 24 h at 20 kHz is
// 1.7e9 rows, 55 GB. A longer log period keeps the simulation at 20 kHz and thins the file.
#include <hdf5.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_log.hpp"
#include "support/build_paths.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int /*signal*/) { g_stop.store(true); }

/// Resident set size of this process, MiB (/proc/self/statm: pages).
double rss_mib() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

/// Peak resident set size, MiB (VmHWM of /proc/self/status).
double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      status >> kib;
      return kib / 1024.0;
    }
  }
  return -1.0;
}

struct FileCheck {
  hsize_t rows = 0;
  std::string problem;  ///< empty when valid
};

/// Reads `name` (rows × width doubles) in slabs of a million rows; `each` sees every slab.
template <typename Each>
hsize_t read_in_slabs(hid_t file, const std::string& name, Each each) {
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("cannot open " + name);
  const hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  const hsize_t width = rank == 2 ? dims[1] : 1;
  constexpr hsize_t kSlab = 1 << 20;
  std::vector<double> buf(static_cast<std::size_t>(kSlab * width));
  for (hsize_t first = 0; first < dims[0]; first += kSlab) {
    const hsize_t count[2] = {std::min(kSlab, dims[0] - first), width};
    const hsize_t start[2] = {first, 0};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hid_t mem = H5Screate_simple(rank, count, nullptr);
    if (H5Dread(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, buf.data()) < 0) {
      throw std::runtime_error("cannot read " + name);
    }
    H5Sclose(mem);
    each(first, buf.data(), static_cast<std::size_t>(count[0] * width));
  }
  H5Sclose(space);
  H5Dclose(ds);
  return dims[0];
}

FileCheck check_file(const std::string& path, double period, hsize_t expected_rows) {
  FileCheck c;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return {0, "cannot open the file"};
  double previous = -1.0;
  c.rows = read_in_slabs(file, "/time/log", [&](hsize_t first, const double* t, std::size_t n) {
    for (std::size_t k = 0; k < n && c.problem.empty(); ++k) {
      const double expected = static_cast<double>(first + k) * period;
      if (!(t[k] > previous) || std::abs(t[k] - expected) > 1e-9 * std::max(1.0, expected)) {
        c.problem = "time row " + std::to_string(first + k) + " is " + std::to_string(t[k]);
      }
      previous = t[k];
    }
  });
  if (c.rows != expected_rows && c.problem.empty()) {
    c.problem = std::to_string(c.rows) + " time rows, expected " + std::to_string(expected_rows);
  }
  for (const char* signal : {"/signals/ref/y", "/signals/stage/y", "/signals/pid/u"}) {
    const hsize_t rows =
        read_in_slabs(file, signal, [&](hsize_t first, const double* v, std::size_t n) {
          for (std::size_t k = 0; k < n && c.problem.empty(); ++k) {
            if (!std::isfinite(v[k]))
              c.problem = std::string(signal) + " row " + std::to_string(first);
          }
        });
    if (rows != c.rows && c.problem.empty()) c.problem = std::string(signal) + " row count differs";
  }
  const hid_t meta = H5Gopen2(file, "/meta", H5P_DEFAULT);
  const hid_t attr = H5Aopen(meta, "status", H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  char* status = nullptr;
  H5Aread(attr, type, &status);
  if (c.problem.empty() && (status == nullptr || std::string(status) != "complete")) {
    c.problem = std::string("/meta status is ") + (status ? status : "missing");
  }
  H5free_memory(status);
  H5Tclose(type);
  H5Aclose(attr);
  H5Gclose(meta);
  H5Fclose(file);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const double hours = argc > 1 ? std::stod(argv[1]) : 24.0;
    const bool logged = !(argc > 2 && std::string(argv[2]) == "none");
    const double log_period = argc > 2 && logged ? std::stod(argv[2]) : 50e-6;
    const std::string out = argc > 3 ? argv[3] : "/tmp/piezosim_soak.h5";
    if (!(hours > 0 && hours <= 1000) || !(log_period >= 50e-6 && log_period <= 3600)) {
      std::fprintf(stderr,
                   "usage: soak [hours (0, 1000]] [log_period_s >= 50e-6 | none] [out.h5]\n");
      return 2;
    }
    const double t_end = hours * 3600.0;
    const piezosim::Scenario sc = piezosim::load_scenario(
        piezosim::testing::source_path("scenarios/quickstart.toml"),
        {"simulation.t_end=" + std::to_string(t_end), "log.period=" + std::to_string(log_period)});
    auto diagram = piezosim::Diagram::build(sc);
    piezosim::Simulator sim(*diagram, sc);
    std::unique_ptr<piezosim::Hdf5Log> log;
    if (logged) {
      log = std::make_unique<piezosim::Hdf5Log>(out, sc.text_as_run);
      log->configure(sc.log);
      std::printf("soak: quickstart, %.6g simulated hours at 20 kHz, log period %.6g s, file %s\n",
                  hours, log_period, out.c_str());
    } else {
      std::printf("soak: quickstart, %.6g simulated hours at 20 kHz, no log\n", hours);
    }
    std::printf("  %8s %10s %10s %12s\n", "sim h", "wall s", "RSS MiB", "instants/s");
    const auto start = Clock::now();
    int next_hour = 0;
    double rss_first = -1.0;
    double rss_max = 0.0;
    // The progress callback comes every ~200 ms of wall time: the row of hour h is the first
    // callback at or past it, with the simulated time it was taken at.
    sim.set_progress_callback([&](double fraction) {
      const double t_sim = fraction * t_end;
      if (t_sim < next_hour * 3600.0) return;
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      const double rss = rss_mib();
      if (rss_first < 0) rss_first = rss;
      rss_max = std::max(rss_max, rss);
      std::printf("  %8.3f %10.1f %10.1f %12.3g\n", t_sim / 3600.0, wall, rss,
                  t_sim * 20000.0 / wall);
      std::fflush(stdout);
      next_hour = static_cast<int>(std::floor(t_sim / 3600.0)) + 1;
    });
    std::signal(SIGINT, on_stop);
    std::signal(SIGTERM, on_stop);
    const piezosim::RunResult r = sim.run(log.get(), &g_stop);
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (log) log->close({}, r.metrics);
    const double rss_end = rss_mib();
    rss_max = std::max(rss_max, rss_end);
    std::printf("  %8.3f %10.1f %10.1f %12.3g  (end)\n", r.stats.t_reached / 3600.0, wall, rss_end,
                r.stats.t_reached * 20000.0 / wall);
    if (r.status == piezosim::RunResult::Status::kFailed) {
      std::printf("soak: run failed: %s\n", r.message.c_str());
      return 3;
    }
    if (r.status == piezosim::RunResult::Status::kInterrupted) {
      std::printf("soak: stopped early (%s): %.3f of %.6g simulated hours\n", r.message.c_str(),
                  r.stats.t_reached / 3600.0, hours);
    }
    std::printf("soak: RSS first hour %.1f MiB, largest %.1f MiB, peak (VmHWM) %.1f MiB\n",
                rss_first, rss_max, peak_rss_mib());
    if (!log) {
      std::printf(
          "soak: %ld instants in %.1f s wall: %.3g instants/s, %.3g simulated s per wall s\n",
          r.stats.instants, wall, static_cast<double>(r.stats.instants) / wall,
          r.stats.t_reached / wall);
      return 0;
    }
    const auto expected_rows = static_cast<hsize_t>(r.stats.logged_rows);
    const auto check_start = Clock::now();
    const FileCheck c = check_file(out, log_period, expected_rows);
    const double check_wall = std::chrono::duration<double>(Clock::now() - check_start).count();
    std::printf(
        "soak: %ld instants, %ld rows logged in %.1f s wall: %.3g instants/s, %.3g rows/s, "
        "%.3g simulated s per wall s\n",
        r.stats.instants, r.stats.logged_rows, wall, static_cast<double>(r.stats.instants) / wall,
        static_cast<double>(r.stats.logged_rows) / wall, r.stats.t_reached / wall);
    std::printf("soak: file %s, %.3g GB, %llu rows: %s (checked in %.1f s)\n", out.c_str(),
                static_cast<double>(std::filesystem::file_size(out)) / 1e9,
                static_cast<unsigned long long>(c.rows),
                c.problem.empty() ? "valid" : ("INVALID: " + c.problem).c_str(), check_wall);
    return c.problem.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soak: %s\n", e.what());
    return 2;
  }
}
