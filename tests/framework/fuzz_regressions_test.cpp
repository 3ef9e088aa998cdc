// The fuzz targets' inputs through the normal build (tests/fuzz/README.md): every input that
// made a fuzzer report something (tests/fuzz/regressions/<target>/) and every seed
// (tests/fuzz/corpus/<target>/) is either accepted or refused with a UserError, never anything
// else. The cases after the loops pin each bug found (docs/reliability.md, "Bugs found").
#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/error.hpp"
#include "framework/scenario.hpp"
#include "fuzz/from_file_input.hpp"
#include "fuzz/overrides_input.hpp"
#include "fuzz/scenario_input.hpp"
#include "output/hdf5_reader.hpp"
#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using piezosim::UserError;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The files of tests/fuzz/<kind>/<target>/ (not .gitkeep), in name order.
std::vector<fs::path> inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = piezosim::testing::source_path("tests/fuzz/" + kind + "/" + target);
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != ".gitkeep") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// What the fuzzer checks, as a test: `run` either returns or throws a UserError.
void accepted_or_user_error(const fs::path& file,
                            const std::function<void(const std::string&)>& run) {
  CAPTURE(file.string());
  const std::string bytes = bytes_of(file);
  try {
    run(bytes);
  } catch (const UserError&) {
    // The clean refusal.
  } catch (const std::exception& e) {
    FAIL("not a UserError: " << e.what());
  }
}

void check_all(const std::string& target, const std::function<void(const std::string&)>& run) {
  REQUIRE(inputs("corpus", target).size() >= 10);  // the seeds are there (make_seeds.py)
  for (const char* kind : {"regressions", "corpus"}) {
    for (const fs::path& f : inputs(kind, target)) accepted_or_user_error(f, run);
  }
  // The inputs that crash HDF5 itself, which the fuzzers read in-process (tests/fuzz/README.md):
  // here they go through piezosim's reading process like any user's file.
  if (fs::exists(piezosim::testing::source_path("tests/fuzz/upstream/" + target))) {
    for (const fs::path& f : inputs("upstream", target)) accepted_or_user_error(f, run);
  }
}

}  // namespace

TEST_CASE("fuzz inputs: scenario loader and diagram build") {
  piezosim::fuzz::prepare_scenario_files();
  check_all("scenario", [](const std::string& text) {
    if (!piezosim::fuzz::loads_plugins(text)) piezosim::fuzz::scenario_input(text);
  });
}

TEST_CASE("fuzz inputs: trajectory.from_file tables") {
  check_all("from_file", [](const std::string& b) { piezosim::fuzz::from_file_input(b); });
}

TEST_CASE("fuzz inputs: --set and [sweep] values") {
  check_all("overrides", [](const std::string& b) { piezosim::fuzz::overrides_input(b); });
}

// ---- The bugs found (docs/reliability.md, "Bugs found"), each pinned to its outcome. ----

namespace {

/// The UserError message with which the fuzz target refuses regressions/from_file/<name>, the
/// file named in it (a failed check, and "", when the input is accepted).
std::string from_file_refusal(const std::string& name) {
  const std::string input =
      bytes_of(piezosim::testing::source_path("tests/fuzz/regressions/from_file/" + name));
  try {
    piezosim::fuzz::from_file_input(input);
  } catch (const UserError& e) {
    const std::string what = e.what();
    CHECK(what.find("table.h5") != std::string::npos);
    return what;
  }
  FAIL("the corrupt file was accepted");
  return {};
}

/// Runs a one-block scenario reading `csv` with trajectory.from_file (hold) for `t_end` s.
piezosim::RunResult run_table(const std::string& csv, const std::string& t_end) {
  const piezosim::testing::TempDir dir;
  const std::string table = dir.write("table.csv", csv);
  const std::string text = "[simulation]\nt_end = " + t_end +
                           "\n\n[[block]]\nname = \"src\"\ntype = \"trajectory.from_file\"\n"
                           "file = \"" +
                           table + "\"\ninterpolation = \"hold\"\n";
  const piezosim::Scenario sc = piezosim::parse_scenario(text, dir.file("s.toml"));
  auto diagram = piezosim::Diagram::build(sc);
  piezosim::Simulator sim(*diagram, sc);
  piezosim::RunResult r = sim.run(nullptr);
  const double* y = diagram->block(diagram->find("src")).outputs()[0].data;
  CHECK(*y == 4.0);  // the last sample, held
  return r;
}

}  // namespace

TEST_CASE("engine time events: every sample time of a long uneven table fires exactly once") {
  // Found probing trajectory.from_file by hand with the fuzz target's kind of input: each
  // instant scanned every time event, so an uneven table of n rows cost O(n²) (2·10⁴ rows:
  // 0.8 s of CPU in release; quadratic beyond). The events are a heap now
  // (framework/engine/parts.hpp); this pins that each still fires exactly once and the held
  // value reaches the table's last row.
  std::string csv = "t,y\n";
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    // Uneven: steps of 1 and 2 µs alternate.
    const double t = 1e-6 * (1.5 * i + 0.5 * (i % 2));
    csv += std::to_string(t) + "," + std::to_string(i == n - 1 ? 4 : i % 3) + "\n";
  }
  const piezosim::RunResult r = run_table(csv, "0.01");
  CHECK(r.status == piezosim::RunResult::Status::kCompleted);
  CHECK(r.stats.time_events == n);
}

TEST_CASE("fuzz finding: an HDF5 file with a corrupt root object header is a clean user error") {
  // regressions/from_file/hdf5_corrupt_root_object_header_leak (from_file_fuzzer): H5Fopen
  // fails inside HDF5 and leaks there (tests/fuzz/lsan.supp); piezosim must still refuse the
  // file with a UserError that names it.
  from_file_refusal("hdf5_corrupt_root_object_header_leak");
}

TEST_CASE("fuzz finding: an evenly spaced table's periodic event ends with the table") {
  // regressions/from_file/uniform_table_periodic_event_never_stops: four rows 1 ns apart
  // declare one periodic event, which fired every nanosecond until t_end, 5·10⁷ instants in the
  // fuzz target's 50 ms (10⁹ in 1 s). It now has a count (TimeEventSpec::count): the table's
  // four samples, then the run goes straight on to t_end.
  const std::string input = bytes_of(piezosim::testing::source_path(
      "tests/fuzz/regressions/from_file/uniform_table_periodic_event_never_stops"));
  piezosim::fuzz::from_file_input(input);  // as the fuzzer runs it: returns, and soon
  const piezosim::RunResult r = run_table(input.substr(1), "0.05");
  CHECK(r.status == piezosim::RunResult::Status::kCompleted);
  CHECK(r.stats.time_events == 4);
  CHECK(r.stats.instants == 5);  // t = 0, 1, 2, 3 ns and t_end
  // The same table for 1e6 s: still four events (the tick is 1 ns, t_end 10^15 ticks).
  const piezosim::RunResult long_run = run_table(input.substr(1), "1e6");
  CHECK(long_run.stats.time_events == 4);
  CHECK(long_run.stats.instants == 5);
}

TEST_CASE("fuzz finding: an HDF5 number of a huge declared size is refused before the read") {
  // regressions/from_file/hdf5_huge_element_size_timeout (from_file_fuzzer, a "timeout"): a
  // corrupt datatype header declared numeric elements of terabytes; H5Dread allocated and
  // cleared a conversion buffer of that size for over a minute. The reader now refuses any
  // number that is not 1 to 16 bytes, naming the dataset.
  from_file_refusal("hdf5_huge_element_size_timeout");
}

TEST_CASE("fuzz finding: a compact HDF5 dataset that stores fewer bytes than it declares") {
  // regressions/from_file/hdf5_compact_layout_overread (from_file_fuzzer, an ASan
  // heap-buffer-overflow inside HDF5's H5D__compact_readvv): the layout message held 3 bytes
  // for a dataset that declares 32. The reader refuses it before H5Dread, naming the dataset.
  CHECK(from_file_refusal("hdf5_compact_layout_overread").find("compact dataset") !=
        std::string::npos);
}

TEST_CASE("fuzz finding: an HDF5 number whose bit fields reach past its size") {
  // regressions/from_file/hdf5_number_bit_fields_stack_overrun (from_file_fuzzer, "stack
  // smashing detected" inside HDF5's H5T__bit_get_d while converting integers to doubles): the
  // integer type's precision and offset reached past its bytes. Refused before the read.
  CHECK(from_file_refusal("hdf5_number_bit_fields_stack_overrun").find("bit fields") !=
        std::string::npos);
}

TEST_CASE("fuzz finding: a corrupt local heap that crashes HDF5 1.10.8 is a clean user error") {
  // upstream/from_file/hdf5_local_heap_null_memcpy (from_file_fuzzer, a SEGV inside HDF5):
  // H5HL_protect allocates the local heap's declared size, the allocation fails, and
  // H5F__accum_read copies into the NULL buffer, inside H5Lexists, HDF5's first lookup (Debian's
  // h5ls and h5dump crash on the file too). It is HDF5's bug; piezosim reads a user's HDF5 file
  // in its reading process piezosim-hdf5-reader, where the crash is an Error naming the file.
  const std::string input = bytes_of(
      piezosim::testing::source_path("tests/fuzz/upstream/from_file/hdf5_local_heap_null_memcpy"));
  const piezosim::testing::TempDir dir;
  const std::string table = dir.write("table.h5", input.substr(1));
  const std::string dataset = piezosim::fuzz::kFromFileModes[input[0] % 4].settings;
  REQUIRE(dataset == "dataset = \"/d\"\ntime_dataset = \"/t\"");

  // The file does crash HDF5 when read in-process (in a child of this test, single-threaded):
  // the test would prove nothing with a file HDF5 reads.
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The crash is the child's own: not doctest's to report (its handlers are inherited), and
    // an ASan build's report of it is not this test's output.
    for (const int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    try {
      piezosim::Hdf5Reader(table, piezosim::Hdf5Isolation::in_process).read("/d");
    } catch (...) {
    }
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK_FALSE((WIFEXITED(status) && WEXITSTATUS(status) == 0));

  // Through the reader: an Error naming the file and the reading process.
  std::string what;
  try {
    piezosim::Hdf5Reader(table).read("/d");
  } catch (const piezosim::Error& e) {
    what = e.what();
  }
  CHECK(what.find("table.h5") != std::string::npos);
  CHECK(what.find("piezosim-hdf5-reader") != std::string::npos);
  CHECK(what.find("the file is corrupt") != std::string::npos);

  // The CLI: status 2, the located message, no crash.
  const std::string scenario = dir.write("s.toml",
                                         "[simulation]\nt_end = 0.01\n\n[[block]]\nname = \"src\"\n"
                                         "type = \"trajectory.from_file\"\nfile = \"table.h5\"\n" +
                                             dataset + "\n");
  const piezosim::testing::CliResult r =
      piezosim::testing::run_cli("run \"" + scenario + "\" -o \"" + dir.file("out.h5") + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("s.toml:8:11: error: block 'src' (trajectory.from_file)") !=
        std::string::npos);
  CHECK(r.output.find("piezosim-hdf5-reader") != std::string::npos);

  // `piezosim identify` on it: the same user error, not a failed identification (status 3).
  const piezosim::testing::CliResult id =
      piezosim::testing::run_cli("identify second_order \"" + table + "\" --input /d --output /t");
  CHECK(id.status == 2);
  CHECK(id.output.find("cannot read the run file") != std::string::npos);
  CHECK(id.output.find("piezosim-hdf5-reader") != std::string::npos);
}
