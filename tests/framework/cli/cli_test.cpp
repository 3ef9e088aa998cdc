// The piezosim command line: exit statuses, messages, the run file it writes.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;

TEST_CASE("cli: --version, --help, blocks, describe") {
  auto v = run_cli("--version");
  CHECK(v.status == 0);
  CHECK(v.output.find("piezosim 0.1.0") == 0);
  CHECK(run_cli("--help").output.find("usage: piezosim") != std::string::npos);
  const auto blocks = run_cli("blocks");
  CHECK(blocks.status == 0);
  for (const char* type : {"control.pid", "daq.sample_hold", "plant.second_order",
                           "trajectory.sine", "math.delay", "metrics.tracking_error"}) {
    CHECK(blocks.output.find(type) != std::string::npos);
  }
  const auto d = run_cli("describe control.pid");
  CHECK(d.status == 0);
  CHECK(d.output.find("kp") != std::string::npos);
  CHECK(d.output.find("period") != std::string::npos);
  const auto bad = run_cli("describe control.pdi");
  CHECK(bad.status == 2);
  CHECK(bad.output.find("did you mean 'control.pid'") != std::string::npos);
  CHECK(run_cli("frobnicate").status == 2);
  CHECK(run_cli("run").status == 2);
}

TEST_CASE("cli: docs/blocks.md is the registry's current output") {
  const auto docs = run_cli("docs");
  REQUIRE(docs.status == 0);
  const std::string committed = read_text(source_path("docs/blocks.md"));
  CHECK_MESSAGE(docs.output == committed,
                "docs/blocks.md is stale: regenerate it with `piezosim docs > docs/blocks.md`");
}

TEST_CASE("cli: run quickstart writes the documented HDF5 layout") {
  TempDir dir;
  const std::string out = dir.file("q.h5");
  const auto r = run_cli("run " + source_path("scenarios/quickstart.toml") + " -o " + out +
                         " --set pid.kp=2.5e5");
  CAPTURE(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("rms_error") != std::string::npos);
  CHECK(r.output.find("steps") != std::string::npos);
  const auto y = read_dataset(out, "/signals/stage/y");
  REQUIRE(y.ok);
  CHECK(y.rows == 4001);
  CHECK(y.cols == 1);
  const auto t = read_dataset(out, "/time/log");
  REQUIRE(t.ok);
  REQUIRE(t.rows == 4001);
  for (hsize_t k = 0; k < t.rows; ++k) CHECK(t.data[k] == static_cast<double>(k) / 20000.0);
  CHECK(has_time_scale(out, "/signals/stage/y"));
  CHECK(read_string_attribute(out, "/signals/stage/y", "units") == "m");
  CHECK(read_string_attribute(out, "/signals/stage/y", "block_type") == "plant.second_order");
  CHECK(read_number_attribute(out, "/signals/stage/y", "sample_period") == 50e-6);
  CHECK(read_string_attribute(out, "/meta", "status") == "completed");
  CHECK(read_number_attribute(out, "/meta", "instants") == 4001);
  CHECK(read_number_attribute(out, "/meta", "steps") == 0);  // the stage is advanced exactly
  const std::string scenario = read_string_dataset(out, "/scenario");
  CHECK(scenario.find("kp = 250000") != std::string::npos);
  const auto rms = read_dataset(out, "/metrics/err/rms_error");
  REQUIRE(rms.ok);
  CHECK(rms.data[0] > 0.0);
  CHECK(rms.data[0] < 1e-5);
}

TEST_CASE("cli: the same scenario gives bit-identical datasets") {
  TempDir dir;
  const std::string a = dir.file("a.h5"), b = dir.file("b.h5");
  const std::string scen = source_path("scenarios/quickstart.toml");
  REQUIRE(run_cli("run " + scen + " -q -o " + a + " --set adc.noise_rms=1e-8").status == 0);
  REQUIRE(run_cli("run " + scen + " -q -o " + b + " --set adc.noise_rms=1e-8").status == 0);
  for (const char* path : {"/signals/stage/y", "/signals/pid/u", "/signals/ref/y", "/time/log"}) {
    const auto da = read_dataset(a, path), db = read_dataset(b, path);
    REQUIRE(da.ok);
    CHECK(da.data == db.data);
  }
  // A different seed gives a different noise sequence.
  const std::string c = dir.file("c.h5");
  REQUIRE(run_cli("run " + scen + " -q -o " + c + " --set adc.noise_rms=1e-8 --set adc.seed=7")
              .status == 0);
  CHECK(read_dataset(a, "/signals/pid/u").data != read_dataset(c, "/signals/pid/u").data);
}

TEST_CASE("cli: user errors exit 2 with file:line:col") {
  TempDir dir;
  const std::string bad =
      dir.write("bad.toml",
                "[simulation]\nt_end = 1.0\n[[block]]\nname = \"s\"\ntype = \"trajectory.sin\"\n");
  const auto r = run_cli("run " + bad);
  CHECK(r.status == 2);
  CHECK(r.output.find("bad.toml:5:8: error: unknown block type 'trajectory.sin'") !=
        std::string::npos);
  CHECK(r.output.find("did you mean 'trajectory.sine'") != std::string::npos);
  CHECK(run_cli("validate " + bad).status == 2);
  CHECK(run_cli("run " + dir.file("missing.toml")).status == 2);
  const auto unwritable =
      run_cli("run " + source_path("scenarios/quickstart.toml") + " -o /nonexistent/dir/x.h5");
  CHECK(unwritable.status == 2);
  CHECK(unwritable.output.find("/nonexistent/dir/x.h5") != std::string::npos);
  const auto set = run_cli("run " + source_path("scenarios/quickstart.toml") + " --set pid.kq=1");
  CHECK(set.status == 2);
  CHECK(set.output.find("did you mean 'kp'") != std::string::npos);
}

TEST_CASE("cli: a diverging run exits 3, names the block, keeps what was logged") {
  TempDir dir;
  const std::string scen = dir.write("blowup.toml", R"([simulation]
t_end = 10.0
[solver]
method = "rk4"
max_step = 1e-2
exact_linear = false
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "unstable"
type = "plant.state_space"
A = [[300.0]]
B = [[1.0]]
C = [[1.0]]
[connections]
unstable.u = "one.y"
[log]
period = 1e-2
signals = ["unstable.y"]
)");
  const std::string out = dir.file("blowup.h5");
  const auto r = run_cli("run " + scen + " -o " + out);
  CAPTURE(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("unstable") != std::string::npos);
  CHECK(r.output.find("is inf") != std::string::npos);
  CHECK(r.output.find("t = 2.53") != std::string::npos);
  const auto y = read_dataset(out, "/signals/unstable/y");
  REQUIRE(y.ok);
  CHECK(y.rows > 100);
  CHECK(std::isfinite(y.data[y.rows - 1]));
  CHECK(read_string_attribute(out, "/meta", "status") == "failed");
  // Advanced exactly instead, the state overflows at an instant: the engine's own check.
  const auto exact = run_cli("run " + scen + " -o " + out + " --set solver.exact_linear=true");
  CAPTURE(exact.output);
  CHECK(exact.status == 3);
  CHECK(exact.output.find("non-finite") != std::string::npos);
  CHECK(exact.output.find("block 'unstable' (plant.state_space): state 0 = inf") !=
        std::string::npos);
}

TEST_CASE("cli: validate --rates prints each block's rate") {
  const auto r = run_cli("validate " + source_path("scenarios/quickstart.toml") + " --rates");
  CAPTURE(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("discrete, period 1/20000 s") != std::string::npos);
  CHECK(r.output.find("continuous") != std::string::npos);
}

TEST_CASE("cli: every scenario under scenarios/ runs") {
  TempDir dir;
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("scenarios"))) {
    if (entry.path().extension() != ".toml") continue;
    CAPTURE(entry.path().string());
    const auto r = run_cli("run " + entry.path().string() + " -q -o " +
                           dir.file(entry.path().stem().string() + ".h5"));
    CAPTURE(r.output);
    CHECK(r.status == 0);
    ++count;
  }
  CHECK(count >= 1);
}

TEST_CASE("cli: Ctrl-C stops the run cleanly with a valid file") {
  TempDir dir;
  const std::string out = dir.file("long.h5");
  // A quickstart that would take minutes; interrupted after half a second.
  const std::string cmd = "sh -c '\"" + cli_path() + "\" run " +
                          source_path("scenarios/quickstart.toml") + " -q -o " + out +
                          " --set simulation.t_end=1000 & pid=$!; sleep 0.7; kill -INT $pid; "
                          "wait $pid; echo status=$?'";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) output += buf;
  pclose(pipe);
  CAPTURE(output);
  CHECK(output.find("status=130") != std::string::npos);
  CHECK(read_string_attribute(out, "/meta", "status") == "interrupted");
  const auto y = read_dataset(out, "/signals/stage/y");
  const auto t = read_dataset(out, "/time/log");
  REQUIRE(y.ok);
  CHECK(y.rows > 0);
  CHECK(y.rows == t.rows);
}
