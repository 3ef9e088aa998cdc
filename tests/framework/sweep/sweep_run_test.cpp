// Running sweeps: every run equals a single `piezosim run --set` of its values, failures stay
// local to their run, the thread count and MPI do not change the results, the summary's layout.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/sweep/sweep.hpp"
#include "output/sweep_file.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"
#include "support/h5_read.hpp"
#include "support/skip.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

/// scenarios/quickstart.toml scaled down to 0.02 s, with `sweep` appended.
std::string small_quickstart(const std::string& sweep) {
  std::string text = read_text(source_path("scenarios/quickstart.toml"));
  text = replace(text, "t_end = 0.2 ", "t_end = 0.02");
  text = replace(text, "t_from = 0.1 ", "t_from = 0.01");
  return text + "\n" + sweep;
}

/// A 1-D string dataset (h5_read.hpp reads numbers only).
std::vector<std::string> read_strings(const std::string& file, const std::string& path) {
  std::vector<std::string> out;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    const hid_t sp = H5Dget_space(ds);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(sp, &n, nullptr);
    const hid_t type = H5Dget_type(ds);
    if (H5Tis_variable_str(type) > 0) {
      std::vector<char*> p(n, nullptr);
      const hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5T_CSET_UTF8);
      if (n > 0 && H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) >= 0) {
        for (char* s : p) {
          out.emplace_back(s != nullptr ? s : "");
          H5free_memory(s);
        }
      }
      H5Tclose(mem);
    } else {  // fixed-length: n cells of the type's size, null-terminated or padded
      const std::size_t width = H5Tget_size(type);
      std::vector<char> cells(n * width + 1, '\0');
      if (n > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data()) >= 0) {
        for (hsize_t i = 0; i < n; ++i) {
          const char* cell = cells.data() + i * width;
          out.emplace_back(cell, strnlen(cell, width));
        }
      }
    }
    H5Tclose(type);
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return out;
}

/// A string array attribute.
std::vector<std::string> read_string_array_attribute(const std::string& file,
                                                     const std::string& object,
                                                     const std::string& name) {
  std::vector<std::string> out;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    const hid_t sp = H5Aget_space(a);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(sp, &n, nullptr);
    std::vector<char*> p(n, nullptr);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5T_CSET_UTF8);
    if (n > 0 && H5Aread(a, mem, p.data()) >= 0) {
      for (char* s : p) {
        out.emplace_back(s != nullptr ? s : "");
        H5free_memory(s);
      }
    }
    H5Tclose(mem);
    H5Sclose(sp);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

/// A string attribute read by opening the object first: through an external link, HDF5 1.10's
/// H5Aopen_by_name cannot read a variable-length string (it looks for it in the wrong file), so
/// h5_read.hpp's read_string_attribute does not work across /runs/<i>.
std::string read_linked_string_attribute(const std::string& file, const std::string& object,
                                         const std::string& name) {
  std::string out;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t o = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  if (o >= 0) {
    const hid_t a = H5Aopen(o, name.c_str(), H5P_DEFAULT);
    if (a >= 0) {
      char* p = nullptr;
      const hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5T_CSET_UTF8);
      if (H5Aread(a, mem, &p) >= 0 && p != nullptr) {
        out = p;
        H5free_memory(p);
      }
      H5Tclose(mem);
      H5Aclose(a);
    }
    H5Oclose(o);
  }
  H5Fclose(f);
  return out;
}

bool link_exists(const std::string& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  const bool yes = H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0;
  H5Fclose(f);
  return yes;
}

void check_same_dataset(const std::string& fa, const std::string& fb, const std::string& path) {
  CAPTURE(fa);
  CAPTURE(fb);
  CAPTURE(path);
  const auto a = read_dataset(fa, path);
  const auto b = read_dataset(fb, path);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  CHECK(a.rows == b.rows);
  CHECK(a.cols == b.cols);
  CHECK(same_bits(a.data, b.data));
}

/// Every column of two sweep files' /summary agrees bit for bit, wall_time excepted.
void check_same_summary(const std::string& a, const std::string& b) {
  const auto cols = read_string_array_attribute(a, "/summary", "columns");
  REQUIRE(!cols.empty());
  CHECK(cols == read_string_array_attribute(b, "/summary", "columns"));
  for (const auto& c : cols) {
    CAPTURE(c);
    if (c == "wall_time") continue;
    const std::string path = "/summary/" + c;
    if (c == "status" || c == "message") {
      CHECK(read_strings(a, path) == read_strings(b, path));
    } else {
      check_same_dataset(a, b, path);
    }
  }
}

const char* kSignals[] = {"/signals/stage/y", "/signals/ref/y", "/signals/pid/u", "/time/log"};
const char* kMetrics[] = {"/metrics/err/rms_error", "/metrics/err/max_abs_error",
                          "/metrics/err/max_error_percent", "/metrics/err/samples"};

}  // namespace

TEST_CASE("sweep: every run equals `piezosim run --set` of its values, bit for bit") {
  TempDir dir;
  const std::string scen =
      dir.write("s.toml", small_quickstart("[sweep]\n\"pid.kp\" = { linspace = [1e5, 3e5, 3] }\n"
                                           "\"pid.ki\" = [1e8, 7.5e8]\n"));
  // The same scenario without [sweep], for the single runs (`run` sweeps a file with [sweep]).
  const std::string plain = dir.write("plain.toml", small_quickstart(""));
  const std::string out = dir.file("sweep.h5");
  const auto r = run_cli("sweep " + scen + " -o " + out + " --threads 2");
  CAPTURE(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("6 completed, 0 failed") != std::string::npos);
  CHECK(r.output.find("grid: pid.kp × pid.ki") != std::string::npos);

  const auto kp = read_dataset(out, "/summary/pid.kp");
  const auto ki = read_dataset(out, "/summary/pid.ki");
  const auto rms = read_dataset(out, "/summary/err.rms_error");
  REQUIRE(kp.rows == 6);
  CHECK(kp.data[2] == 2e5);
  CHECK(ki.data[3] == 7.5e8);
  CHECK(read_strings(out, "/summary/status") == std::vector<std::string>(6, "completed"));
  for (std::size_t i = 0; i < 6; ++i) {
    CAPTURE(i);
    const std::string single = dir.file("single" + std::to_string(i) + ".h5");
    const auto s = run_cli("run " + plain + " -q -o " + single +
                           " --set pid.kp=" + exact_number_text(kp.data[i]) +
                           " --set pid.ki=" + exact_number_text(ki.data[i]));
    CAPTURE(s.output);
    REQUIRE(s.status == 0);
    const std::string run_file = dir.file("sweep.runs/" + std::to_string(i) + ".h5");
    for (const char* m : kMetrics) check_same_dataset(single, run_file, m);
    for (const char* sig : kSignals) check_same_dataset(single, run_file, sig);
    // The summary holds the same metric, and /runs/<i> reaches the run file.
    const auto single_rms = read_dataset(single, "/metrics/err/rms_error");
    CHECK(same_bits({rms.data[i]}, single_rms.data));
    const std::string via_link = "/runs/" + std::to_string(i);
    const auto linked = read_dataset(out, via_link + "/metrics/err/rms_error");
    REQUIRE(linked.ok);
    CHECK(same_bits(linked.data, single_rms.data));
    CHECK(read_number_attribute(out, via_link, "pid.kp") == kp.data[i]);
    CHECK(read_number_attribute(out, via_link, "sweep_index") == static_cast<double>(i));
    CHECK(read_string_attribute(run_file, "/meta", "status") == "completed");
    CHECK(read_string_attribute(run_file, "/meta", "overrides") ==
          read_string_attribute(single, "/meta", "overrides"));
  }
}

TEST_CASE("sweep: the summary file, its attributes and the CSV") {
  TempDir dir;
  const std::string scen =
      dir.write("s.toml", small_quickstart("[sweep]\nmode = \"zip\"\n\"pid.kp\" = [1e5, 2e5]\n"
                                           "\"pid.kd\" = [10.0, 30.0]\n"));
  const std::string out = dir.file("z.h5");
  const auto r = run_cli("sweep " + scen + " -o " + out + " -q");
  CAPTURE(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.empty());
  CHECK(read_string_attribute(out, "/sweep", "mode") == "zip");
  CHECK(read_string_attribute(out, "/sweep", "status") == "completed");
  CHECK(read_number_attribute(out, "/sweep", "runs") == 2);
  CHECK(read_number_attribute(out, "/sweep", "completed") == 2);
  CHECK(read_string_array_attribute(out, "/sweep", "parameters") ==
        std::vector<std::string>{"pid.kp", "pid.kd"});
  CHECK(read_string_attribute(out, "/summary/pid.kd", "units") == "s");
  CHECK(read_string_attribute(out, "/summary/pid.kd", "kind") == "parameter");
  CHECK(read_string_attribute(out, "/summary/err.rms_error", "units") == "m");
  CHECK(read_string_attribute(out, "/summary/err.rms_error", "kind") == "metric");
  CHECK(read_string_dataset(out, "/scenario").find("[sweep]") != std::string::npos);
  const auto cols = read_string_array_attribute(out, "/summary", "columns");
  REQUIRE(cols.size() >= 6);
  CHECK(cols[0] == "index");
  CHECK(cols[1] == "status");
  CHECK(cols[2] == "pid.kp");
  CHECK(cols[3] == "pid.kd");
  CHECK(cols[4] == "err.max_abs_error");
  CHECK(cols.back() == "message");

  const std::string csv = read_text(dir.file("z.csv"));
  CAPTURE(csv);
  std::string header;
  for (const auto& c : cols) header += (header.empty() ? "" : ",") + c;
  CHECK(csv.rfind(header + "\n", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
  CHECK(csv.find("\n1,completed,2e+05,30.0,") != std::string::npos);
  // The CSV's metric is the summary's, exactly.
  const auto rms = read_dataset(out, "/summary/err.rms_error");
  CHECK(csv.find("," + exact_number_text(rms.data[1]) + ",") != std::string::npos);
  CHECK(std::filesystem::exists(dir.file("z.runs/0.h5")));
  CHECK(std::filesystem::exists(dir.file("z.runs/1.h5")));
}

TEST_CASE("sweep: a diverging run fails alone, the others complete, exit status 3") {
  TempDir dir;
  const std::string scen = dir.write("blowup.toml", R"([simulation]
t_end = 10.0
[solver]
method = "rk4"
max_step = 1e-2
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "unstable"
type = "plant.state_space"
A = [[-1.0]]
B = [[1.0]]
C = [[1.0]]
[connections]
unstable.u = "one.y"
[log]
period = 1e-2
signals = ["unstable.y"]
[sweep]
"unstable.A" = [-1.0, 300.0, -2.0]
)");
  const std::string out = dir.file("b.h5");
  const auto r = run_cli("sweep " + scen + " -o " + out + " --threads 2");
  CAPTURE(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("2 completed, 1 failed") != std::string::npos);
  CHECK(r.output.find("run 1 (unstable.A=300.0) failed") != std::string::npos);
  CHECK(r.output.find("unstable") != std::string::npos);
  const auto status = read_strings(out, "/summary/status");
  CHECK(status == std::vector<std::string>{"completed", "failed", "completed"});
  const auto message = read_strings(out, "/summary/message");
  REQUIRE(message.size() == 3);
  CHECK(message[0].empty());
  CHECK(message[1].find("non-finite") != std::string::npos);
  CHECK(message[1].find("inf") != std::string::npos);
  const auto t = read_dataset(out, "/summary/t_reached");
  CHECK(t.data[0] == 10.0);
  CHECK(t.data[1] < 3.0);
  CHECK(t.data[2] == 10.0);
  CHECK(read_string_attribute(out, "/sweep", "status") == "some runs failed");
  CHECK(read_number_attribute(out, "/sweep", "failed") == 1);
  // The failed run's file keeps what was logged, like `piezosim run`.
  const std::string failed = dir.file("b.runs/1.h5");
  CHECK(read_string_attribute(failed, "/meta", "status") == "failed");
  const auto y = read_dataset(failed, "/signals/unstable/y");
  REQUIRE(y.ok);
  CHECK(y.rows > 100);
  CHECK(read_string_attribute(dir.file("b.runs/2.h5"), "/meta", "status") == "completed");
  CHECK(read_text(dir.file("b.csv")).find("1,failed,300.0,") != std::string::npos);
}

TEST_CASE("sweep: a combination that is not a valid scenario is reported as invalid") {
  TempDir dir;
  const std::string scen =
      dir.write("s.toml", small_quickstart("[sweep]\n\"stage.zeta\" = [0.3, -1.0, 0.5]\n"));
  const std::string out = dir.file("v.h5");
  const auto r = run_cli("sweep " + scen + " -o " + out);
  CAPTURE(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("run 1 (stage.zeta=-1.0) invalid") != std::string::npos);
  CHECK(read_strings(out, "/summary/status") ==
        std::vector<std::string>{"completed", "invalid", "completed"});
  CHECK(read_strings(out, "/summary/message")[1].find("zeta") != std::string::npos);
  CHECK(link_exists(out, "/runs/0"));
  CHECK_FALSE(link_exists(out, "/runs/1"));
  CHECK(link_exists(out, "/runs/2"));
  const auto rms = read_dataset(out, "/summary/err.rms_error");
  CHECK(std::isnan(rms.data[1]));
  CHECK(std::isfinite(rms.data[2]));
}

TEST_CASE("sweep: 1 thread and 2 threads give identical results") {
  TempDir dir;
  const std::string scen =
      dir.write("s.toml", small_quickstart("[sweep]\nmode = \"monte_carlo\"\nruns = 7\nseed = 3\n"
                                           "\"stage.wn\" = { normal = [2700.0, 100.0] }\n"
                                           "\"pid.kp\" = { uniform = [1e5, 3e5] }\n"));
  const std::string one = dir.file("one.h5");
  const std::string two = dir.file("two.h5");
  const auto r1 = run_cli("sweep " + scen + " -o " + one + " --threads 1 -q");
  const auto r2 = run_cli("sweep " + scen + " -o " + two + " -j 2 -q");
  CAPTURE(r1.output);
  CAPTURE(r2.output);
  REQUIRE(r1.status == 0);
  REQUIRE(r2.status == 0);
  CHECK(read_number_attribute(one, "/sweep", "threads") == 1);
  CHECK(read_number_attribute(two, "/sweep", "threads") == 2);
  CHECK(read_number_attribute(one, "/sweep", "seed") == 3);
  check_same_summary(one, two);
  // The path taken with a libhdf5 that is not thread-safe (each logged run holds the HDF5 mutex).
  const std::string serial = dir.file("serial.h5");
  const auto help = run_shell("PIEZOSIM_HDF5_ASSUME_UNSAFE=1 \"" + cli_path() + "\" sweep --help");
  CHECK(help.output.find("HDF5 thread-safe: no") != std::string::npos);
  const auto r4 = run_shell("PIEZOSIM_HDF5_ASSUME_UNSAFE=1 \"" + cli_path() + "\" sweep " + scen +
                            " -o " + serial + " -j 2 -q");
  CAPTURE(r4.output);
  REQUIRE(r4.status == 0);
  check_same_summary(one, serial);
  for (int i = 0; i < 7; ++i) {
    for (const char* sig : kSignals) {
      check_same_dataset(dir.file("one.runs/" + std::to_string(i) + ".h5"),
                         dir.file("two.runs/" + std::to_string(i) + ".h5"), sig);
      check_same_dataset(dir.file("one.runs/" + std::to_string(i) + ".h5"),
                         dir.file("serial.runs/" + std::to_string(i) + ".h5"), sig);
    }
  }
}

TEST_CASE("sweep: run_sweep in process, metrics only, more threads than runs") {
  const SweepPlan plan = plan_sweep(
      small_quickstart("[sweep]\n\"pid.kp\" = [1e5, 2e5, 3e5]\n\"pid.kd\" = [0.0, 20.0]\n"),
      "inproc.toml");
  TempDir dir;
  SweepOptions opt;
  SweepFile files;  // the HDF5 files (output/sweep_file.hpp)
  opt.output = dir.file("m.h5");
  opt.threads = 16;
  opt.write_runs = false;
  const SweepOutcome o = run_sweep(plan, opt, files);
  CHECK(o.exit_status == 0);
  CHECK(o.threads == 6);
  REQUIRE(o.runs.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(o.runs[i].index == i);
    CHECK(o.runs[i].status == RunStatus::kCompleted);
    CHECK_FALSE(o.runs[i].has_file);
    CHECK(o.runs[i].metrics.size() == 4);
  }
  CHECK(o.runs_dir.empty());
  CHECK_FALSE(std::filesystem::exists(dir.file("m.runs")));
  CHECK_FALSE(link_exists(opt.output, "/runs/0"));
  const auto rms = read_dataset(opt.output, "/summary/err.rms_error");
  REQUIRE(rms.rows == 6);
  CHECK(same_bits({rms.data[3]}, {o.runs[3].metrics[1].value}));
  // The same plan on one thread: the same numbers.
  opt.threads = 1;
  opt.output = dir.file("m1.h5");
  const SweepOutcome o1 = run_sweep(plan, opt, files);
  for (std::size_t i = 0; i < 6; ++i) {
    REQUIRE(o1.runs[i].metrics.size() == o.runs[i].metrics.size());
    for (std::size_t k = 0; k < o.runs[i].metrics.size(); ++k) {
      CHECK(same_bits({o1.runs[i].metrics[k].value}, {o.runs[i].metrics[k].value}));
    }
  }
}

TEST_CASE("sweep: command-line errors exit 2") {
  TempDir dir;
  const std::string scen = dir.write("s.toml", small_quickstart("[sweep]\n\"pid.kp\" = [1e5]\n"));
  CHECK(run_cli("sweep").status == 2);
  CHECK(run_cli("sweep " + scen + " --threads 0").status == 2);
  CHECK(run_cli("sweep " + scen + " --bogus").status == 2);
  const auto none =
      run_cli("sweep " + source_path("scenarios/quickstart.toml") + " -o " + dir.file("x.h5"));
  CHECK(none.status == 2);
  CHECK(none.output.find("has no [sweep] table") != std::string::npos);
  const auto set = run_cli("sweep " + scen + " --set pid.kp=3 -o " + dir.file("y.h5"));
  CHECK(set.status == 2);
  CHECK(set.output.find("is swept and also set") != std::string::npos);
  const auto bad = run_cli("sweep " + scen + " -o /nonexistent/dir/x.h5");
  CHECK(bad.status == 2);
  CHECK(bad.output.find("/nonexistent/dir/x.h5") != std::string::npos);
  const auto help = run_cli("sweep --help");
  CHECK(help.status == 0);
  CHECK(help.output.find("MPI: ") != std::string::npos);
}

TEST_CASE("sweep: under mpirun -n 2 the result equals the threaded run") {
  if (const std::string missing = mpi_missing("sweep"); !missing.empty()) {
    testing::skip(missing);
    return;
  }
  TempDir dir;
  const std::string scen =
      dir.write("s.toml", small_quickstart("[sweep]\n\"pid.kp\" = { linspace = [1e5, 3e5, 5] }\n"
                                           "\"stage.zeta\" = [0.3, -1.0]\n"));  // some runs invalid
  const std::string threaded = dir.file("threaded.h5");
  const std::string mpi = dir.file("mpi.h5");
  const auto t = run_cli("sweep " + scen + " -o " + threaded + " --threads 2 -q");
  CAPTURE(t.output);
  CHECK(t.status == 3);
  const auto m = run_mpi(2, "sweep " + scen + " -o " + mpi + " --threads 1 -q");
  CAPTURE(m.output);
  CHECK(m.status == 3);
  CHECK(read_number_attribute(mpi, "/sweep", "ranks") == 2);
  CHECK(read_number_attribute(threaded, "/sweep", "ranks") == 1);
  check_same_summary(threaded, mpi);
  for (int i = 0; i < 10; ++i) {
    CAPTURE(i);
    const std::string path = "/runs/" + std::to_string(i);
    CHECK(link_exists(threaded, path) == link_exists(mpi, path));
    if (!link_exists(mpi, path)) continue;
    for (const char* sig : kSignals) check_same_dataset(threaded, mpi, path + sig);
    for (const char* met : kMetrics) check_same_dataset(threaded, mpi, path + met);
  }
}

TEST_CASE("sweep: Ctrl-C stops the sweep, the summary says which runs ran") {
  TempDir dir;
  const std::string out = dir.file("long.h5");
  // Twelve runs that would take minutes each; interrupted after 0.7 s.
  const std::string cmd = "sh -c '\"" + cli_path() + "\" sweep " +
                          source_path("scenarios/sweep_pid_gains.toml") + " -q -o " + out +
                          " -j 2 --set simulation.t_end=1000 & pid=$!; sleep 0.7; "
                          "kill -INT $pid; wait $pid; echo status=$?'";
  const auto r = run_shell(cmd);
  CAPTURE(r.output);
  CHECK(r.output.find("status=130") != std::string::npos);
  CHECK(read_string_attribute(out, "/sweep", "status") == "interrupted");
  const auto status = read_strings(out, "/summary/status");
  REQUIRE(status.size() == 12);
  CHECK(std::count(status.begin(), status.end(), "interrupted") == 2);
  CHECK(std::count(status.begin(), status.end(), "not run") == 10);
  for (std::size_t i = 0; i < status.size(); ++i) {
    CAPTURE(i);
    const std::string path = "/runs/" + std::to_string(i);
    CHECK(link_exists(out, path) == (status[i] == "interrupted"));
    if (status[i] != "interrupted") continue;
    CHECK(read_linked_string_attribute(out, path + "/meta", "status") == "interrupted");
    const auto y = read_dataset(out, path + "/signals/stage/y");
    const auto t = read_dataset(out, path + "/time/log");
    REQUIRE(y.ok);
    CHECK(y.rows > 0);
    CHECK(y.rows == t.rows);
  }
}
