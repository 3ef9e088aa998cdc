// Output faults of `piezosim run` and `sweep` (issue #15): an output folder that is missing or
// read-only is a user error before any simulation; a full disk stops the run with status 3 and
// a file that holds every row written before; SIGTERM stops it like Ctrl-C (status 143, a
// valid file); a run that fails before its first row leaves an existing file untouched.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/skip.hpp"

using namespace piezosim::testing;
namespace fs = std::filesystem;

namespace {

const std::string kQuickstart = source_path("scenarios/quickstart.toml");

/// A folder mounted read-only or as a small tmpfs for one test, unmounted when done. `ok` is
/// false where mounting is not allowed (no CAP_SYS_ADMIN: CI containers).
class Mount {
 public:
  Mount(const std::string& folder, unsigned long flags, const std::string& options)
      : folder_(folder) {
    fs::create_directories(folder);
    ok_ = ::mount("tmpfs", folder.c_str(), "tmpfs", flags, options.c_str()) == 0;
  }
  ~Mount() {
    if (ok_) ::umount2(folder_.c_str(), MNT_DETACH);
  }
  Mount(const Mount&) = delete;
  Mount& operator=(const Mount&) = delete;
  bool ok() const { return ok_; }

 private:
  std::string folder_;
  bool ok_ = false;
};

/// A float64 dataset of a file that may still carry the SWMR writer's marks (a run that could
/// not close it): opened normally, else as a SWMR reader. Empty when it cannot be read.
std::vector<double> read_swmr(const std::string& path, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  std::vector<double> data;
  if (f < 0) return data;
  const hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    const hid_t space = H5Dget_space(ds);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    data.resize(static_cast<std::size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
    if (H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
      data.clear();
    }
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return data;
}

/// The /meta status attribute of a file closed normally ("" when absent).
std::string meta_status(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "";
  std::string status;
  const hid_t attr = H5Aopen_by_name(f, "/meta", "status", H5P_DEFAULT, H5P_DEFAULT);
  if (attr >= 0) {
    const hid_t type = H5Aget_type(attr);
    if (H5Tis_variable_str(type) > 0) {
      char* text = nullptr;
      if (H5Aread(attr, type, &text) >= 0 && text != nullptr) status = text;
      H5free_memory(text);
    } else {
      std::string buf(H5Tget_size(type), '\0');
      if (H5Aread(attr, type, buf.data()) >= 0) status = buf.c_str();
    }
    H5Tclose(type);
    H5Aclose(attr);
  }
  H5Fclose(f);
  return status;
}

}  // namespace

TEST_CASE("output faults: an output in a missing folder is a user error before the run") {
  TempDir dir;
  const std::string out = dir.file("no_such_folder/run.h5");
  const auto r = run_cli("run \"" + kQuickstart + "\" -o \"" + out + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("cannot create the output file '" + out + "'") != std::string::npos);
  CHECK(r.output.find("simulated") == std::string::npos);  // no run summary: nothing was run
  CHECK_FALSE(fs::exists(dir.file("no_such_folder")));

  TempDir sweep_dir;
  const std::string sweep = source_path("scenarios/sweep_pid_gains.toml");
  const auto s = run_cli("sweep \"" + sweep + "\" -q -o \"" + out + "\"");
  CHECK(s.status == 2);
  CHECK(s.output.find(out) != std::string::npos);
}

TEST_CASE("output faults: an output in a read-only folder is a user error before the run") {
  TempDir dir;
  const std::string folder = dir.file("read_only");
  fs::create_directories(folder);
  ::chmod(folder.c_str(), 0555);
  // Root writes into a 0555 folder all the same: then a read-only mount makes it read-only.
  std::unique_ptr<Mount> mount;
  if (::access(folder.c_str(), W_OK) == 0) {
    mount = std::make_unique<Mount>(folder, MS_RDONLY, "size=64k");
    if (!mount->ok()) {
      skip("running as root and mounting is not allowed here: no read-only folder to test");
      return;
    }
  }
  const std::string out = folder + "/run.h5";
  const auto r = run_cli("run \"" + kQuickstart + "\" -o \"" + out + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("cannot create the output file '" + out + "'") != std::string::npos);
  CHECK(r.output.find("simulated") == std::string::npos);

  const auto s = run_cli("sweep \"" + source_path("scenarios/sweep_pid_gains.toml") +
                         "\" -q -o \"" + out + "\"");
  CHECK(s.status == 2);
  CHECK(s.output.find(out) != std::string::npos);
}

TEST_CASE("output faults: a full disk stops the run with status 3, the file keeps its rows") {
  TempDir dir;
  const std::string folder = dir.file("small_disk");
  // 1 MiB holds ~30 000 rows of the quickstart's 32-byte rows; 60 s of it would be 38 MB.
  Mount mount(folder, 0, "size=1m");
  if (!mount.ok()) {
    skip("mounting a small tmpfs is not allowed here (needs CAP_SYS_ADMIN)");
    return;
  }
  const std::string out = folder + "/full.h5";
  const auto r =
      run_cli("run \"" + kQuickstart + "\" -q --set simulation.t_end=60 -o \"" + out + "\"");
  CHECK(r.status == 3);
  CHECK(r.output.find("the disk is full") != std::string::npos);
  REQUIRE(fs::exists(out));

  // Every row that reached the file is whole and right: time at 50 µs steps from 0, the
  // signals at least as long (they are written first), finite, the reference the scenario's sine.
  // The file may keep the SWMR writer's marks: closing it needed space too.
  const auto t = read_swmr(out, "/time/log");
  const auto ref = read_swmr(out, "/signals/ref/y");
  const auto stage = read_swmr(out, "/signals/stage/y");
  MESSAGE("rows in the full disk's file: " << t.size());
  CHECK(t.size() > 4096);  // at least one chunk was written before the disk filled
  CHECK(ref.size() >= t.size());
  CHECK(stage.size() >= t.size());
  for (std::size_t k = 0; k < t.size() && k < ref.size() && k < stage.size(); ++k) {
    const double tk = 50e-6 * static_cast<double>(k);
    REQUIRE(t[k] == doctest::Approx(tk).epsilon(1e-12));
    REQUIRE(ref[k] == doctest::Approx(15e-6 + 15e-6 * std::sin(2 * M_PI * 50 * tk)).epsilon(1e-9));
    REQUIRE(std::isfinite(stage[k]));
  }
}

TEST_CASE("output faults: SIGTERM stops a run like Ctrl-C: status 143 and a valid file") {
  TempDir dir;
  const std::string out = dir.file("terminated.h5");
  const std::string log = dir.file("terminated.txt");
  std::fflush(nullptr);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const std::string redirect = log;
    std::freopen(redirect.c_str(), "w", stderr);
    ::execl(cli_path().c_str(), cli_path().c_str(), "run", kQuickstart.c_str(), "-q", "--set",
            "simulation.t_end=1e5", "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The file takes its name at the first row: then the run is under way.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(out) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  REQUIRE(::kill(child, SIGTERM) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  CHECK(read_text(log).find("terminated") != std::string::npos);
  CHECK(meta_status(out) == "interrupted");  // closed normally: a plain open works
  const auto t = read_dataset(out, "/time/log");
  const auto y = read_dataset(out, "/signals/stage/y");
  REQUIRE(t.ok);
  CHECK(t.rows > 0);
  CHECK(y.rows == t.rows);
}

TEST_CASE("output faults: a run that fails before its first row leaves an existing file as is") {
  TempDir dir;
  const std::string out = dir.file("precious.h5");
  const std::string precious = "an earlier run's results\n";
  dir.write("precious.h5", precious);

  // A user error (an unknown parameter), then a failure at the first instant (t_from of a
  // metric after t_end is refused at load; a plugin block throwing at t = 0 fails the run).
  const auto user_error =
      run_cli("run \"" + kQuickstart + "\" -q --set pid.no_such_gain=1 -o \"" + out + "\"");
  CHECK(user_error.status == 2);
  CHECK(read_text(out) == precious);

  const std::string scen = dir.write(
      "fails_at_once.toml", "plugins = [\"" + build_paths().plugin_dir +
                                "/libpz_faulty_blocks.so\"]\n[simulation]\nt_end = 0.01\n"
                                "[[block]]\nname = \"src\"\ntype = \"trajectory.constant\"\n"
                                "value = 1.0\n[[block]]\nname = \"bad\"\ntype = "
                                "\"faulty.throws\"\nat = 0.0\n[connections]\nbad.u = \"src.y\"\n"
                                "[log]\nsignals = [\"bad.y\"]\nperiod = 1e-3\n");
  const auto failed = run_cli("run \"" + scen + "\" -q -o \"" + out + "\"");
  CHECK(failed.status == 3);
  CHECK(failed.output.find("block 'bad' (faulty.throws) threw at t = 0 s") != std::string::npos);
  CHECK(failed.output.find(out + " is untouched") != std::string::npos);
  CHECK(read_text(out) == precious);
  CHECK_FALSE(fs::exists(out + ".partial"));

  // A run that logs replaces it.
  const auto ok = run_cli("run \"" + kQuickstart + "\" -q -o \"" + out + "\"");
  CHECK(ok.status == 0);
  CHECK(meta_status(out) == "completed");
  CHECK_FALSE(fs::exists(out + ".partial"));
}
