// The [sweep] table: expansion of grid / zip / monte_carlo, exact value texts, seeded draws,
// and every user error with its file:line:col.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "framework/sweep/draws.hpp"
#include "framework/sweep/record_bytes.hpp"
#include "framework/sweep/sweep.hpp"
#include "framework/toml_param_value.hpp"
#include "support/pid_loop_fixture.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

// A small valid loop; the tests append a [sweep] table to it.
const std::string kBase = piezosim::testing::PidLoop{}.text();

/// The line of "[sweep]" when it is appended to kBase.
const int kSweepLine = [] {
  int lines = 1;
  for (const char c : kBase) lines += c == '\n';
  return lines;
}();

SweepSpec spec_of(const std::string& sweep) {
  const std::string text = kBase + sweep;
  const Scenario base = parse_scenario(text, "t.toml");
  return parse_sweep(text, "t.toml", &base);
}

double num(const SweepSpec& s, std::size_t run, std::size_t param) {
  return s.values[run][param].number;
}

/// Parsing `sweep` (appended to kBase) fails with `message` at line kSweepLine + `offset`.
void sweep_should_fail(const std::string& sweep, const std::string& message, int offset,
                       const std::string& hint = {}) {
  CAPTURE(sweep);
  try {
    (void)plan_sweep(kBase + sweep, "t.toml");
    FAIL("no error; expected: " << message);
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find(message) != std::string::npos);
    CHECK(what.find("hint:") != std::string::npos);
    CHECK(e.where().file == "t.toml");
    CHECK(e.where().line == static_cast<std::uint32_t>(kSweepLine + offset));
    CHECK(e.where().column > 0);
    if (!hint.empty()) CHECK(what.find(hint) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("sweep: grid is every combination, the last key varying fastest") {
  const auto s = spec_of(R"([sweep]
mode = "grid"
"pid.kp" = { linspace = [1e5, 3e5, 3] }
"pid.ki" = [1e8, 5e8]
)");
  CHECK(s.mode == SweepSpec::Mode::kGrid);
  REQUIRE(s.parameters.size() == 2);
  CHECK(s.parameters[0].name == "pid.kp");
  CHECK(s.parameters[1].name == "pid.ki");
  CHECK(s.parameters[1].unit == "/s");
  REQUIRE(s.size() == 6);
  const double kp[] = {1e5, 1e5, 2e5, 2e5, 3e5, 3e5};
  const double ki[] = {1e8, 5e8, 1e8, 5e8, 1e8, 5e8};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(num(s, i, 0) == kp[i]);
    CHECK(num(s, i, 1) == ki[i]);
  }
  CHECK(s.overrides(3) == std::vector<std::string>{"pid.kp=2e+05", "pid.ki=5e+08"});
}

TEST_CASE("sweep: the written order decides the grid, not the alphabet, mode defaults to grid") {
  const auto s = spec_of(R"([sweep]
"stage.zeta" = [0.1, 0.2]
"pid.kp" = [1.0, 2.0, 3.0]
)");
  REQUIRE(s.parameters.size() == 2);
  CHECK(s.parameters[0].name == "stage.zeta");
  CHECK(s.parameters[1].name == "pid.kp");
  CHECK(s.size() == 6);
  CHECK(num(s, 1, 0) == 0.1);
  CHECK(num(s, 1, 1) == 2.0);
}

TEST_CASE("sweep: an unquoted dotted key works like a quoted one") {
  const auto s = spec_of(R"([sweep]
pid.kp = [1.0, 2.0]
pid.kd = { linspace = [0, 1, 2] }
)");
  REQUIRE(s.parameters.size() == 2);
  CHECK(s.parameters[0].name == "pid.kp");
  CHECK(s.parameters[1].name == "pid.kd");
  CHECK(s.size() == 4);
}

TEST_CASE("sweep: linspace and logspace hit their end points exactly") {
  const auto s = spec_of(R"([sweep]
mode = "zip"
"pid.kp" = { linspace = [0.1, 0.7, 7] }
"pid.ki" = { logspace = [1e5, 1e7, 7] }
)");
  REQUIRE(s.size() == 7);
  CHECK(num(s, 0, 0) == 0.1);
  CHECK(num(s, 6, 0) == 0.7);
  CHECK(num(s, 3, 0) == doctest::Approx(0.4).epsilon(1e-15));
  CHECK(num(s, 0, 1) == 1e5);
  CHECK(num(s, 6, 1) == 1e7);
  CHECK(num(s, 3, 1) == doctest::Approx(1e6).epsilon(1e-14));  // values, not exponents
  const auto one = spec_of("[sweep]\n\"pid.kp\" = { linspace = [2.5, 9.0, 1] }\n");
  REQUIRE(one.size() == 1);
  CHECK(num(one, 0, 0) == 2.5);
}

TEST_CASE("sweep: zip pairs the lists one to one") {
  const auto s = spec_of(R"([sweep]
mode = "zip"
"pid.kp" = [1.0, 2.0, 3.0]
"stage.zeta" = [0.1, 0.2, 0.3]
)");
  REQUIRE(s.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(num(s, i, 0) == static_cast<double>(i + 1));
    CHECK(num(s, i, 1) == std::vector<double>{0.1, 0.2, 0.3}[i]);
  }
}

TEST_CASE("sweep: list values keep their TOML kind") {
  const auto s = spec_of(R"([sweep]
mode = "zip"
"pid.kp" = [1, 2.5]
"ref.frequency" = [10, 20]
)");
  REQUIRE(s.size() == 2);
  CHECK(s.values[0][0].kind == SweepValue::Kind::kInteger);
  CHECK(s.values[1][0].kind == SweepValue::Kind::kNumber);
  CHECK(s.overrides(0) == std::vector<std::string>{"pid.kp=1", "ref.frequency=10"});
  CHECK(s.overrides(1) == std::vector<std::string>{"pid.kp=2.5", "ref.frequency=20"});
}

TEST_CASE("sweep: value texts read back to the same double") {
  const double samples[] = {
      0.1,      1.0 / 3.0, 2e5,     166666.66666666666,     1e-300,
      5e-324,   1.7e308,   -2.5e-7, 12345678901234567890.0, 9007199254740993.0,
      123456.0, -0.0,      0.0};
  for (const double v : samples) {
    const std::string t = exact_number_text(v);
    CAPTURE(t);
    const double back = std::strtod(t.c_str(), nullptr);
    CHECK(std::memcmp(&back, &v, sizeof v) == 0);
    // and through the same path an override takes
    const auto r = toml::parse("v = " + t);
    const auto* node = r.get("v");
    REQUIRE(node != nullptr);
    const double via_toml = node->is_integer() ? static_cast<double>(node->as_integer()->get())
                                               : node->as_floating_point()->get();
    CHECK(node->is_floating_point());
    CHECK(std::memcmp(&via_toml, &v, sizeof v) == 0);
  }
  CHECK(exact_number_text(0.1) == "0.1");
  CHECK(exact_number_text(-0.0) == "-0.0");
  CHECK(exact_number_text(300.0) == "300.0");
  CHECK(exact_number_text(2e5) == "2e+05");
  std::uint64_t state = 12345;
  for (int i = 0; i < 20000; ++i) {  // random bit patterns
    state = sweep_random::mix(state + 0x9e3779b97f4a7c15ULL);
    double v;
    std::memcpy(&v, &state, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string t = exact_number_text(v);
    const double back = std::strtod(t.c_str(), nullptr);
    REQUIRE_MESSAGE(std::memcmp(&back, &v, sizeof v) == 0, t);
  }
}

TEST_CASE("sweep: monte_carlo draws are reproducible and depend only on seed, name and run") {
  const std::string mc = R"([sweep]
mode = "monte_carlo"
runs = 200
seed = 7
"stage.wn" = { normal = [2700.0, 50.0] }
"pid.kp" = { uniform = [1e5, 3e5] }
)";
  const auto a = spec_of(mc);
  const auto b = spec_of(mc);
  REQUIRE(a.size() == 200);
  CHECK(a.seed == 7);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.values[i][0] == b.values[i][0]);
    CHECK(a.values[i][1] == b.values[i][1]);
    CHECK(num(a, i, 1) >= 1e5);
    CHECK(num(a, i, 1) < 3e5);
  }
  // Another seed, another sample.
  std::string other = mc;
  other.replace(other.find("seed = 7"), 8, "seed = 8");
  const auto c = spec_of(other);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += num(a, i, 0) == num(c, i, 0);
  CHECK(same == 0);
  // More runs extend the sample; the order of the keys does not matter.
  const auto d = spec_of(R"([sweep]
mode = "monte_carlo"
seed = 7
runs = 300
"pid.kp" = { uniform = [1e5, 3e5] }
"stage.wn" = { normal = [2700.0, 50.0] }
)");
  REQUIRE(d.size() == 300);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(d.values[i][1] == a.values[i][0]);
    CHECK(d.values[i][0] == a.values[i][1]);
  }
}

TEST_CASE("sweep: monte_carlo draws have the asked distribution") {
  const std::size_t n = 20000;
  double sum = 0, sum2 = 0, usum = 0, umin = 1e300, umax = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = sweep_random::normal(3, "a.b", i, 10.0, 2.0);
    sum += z;
    sum2 += z * z;
    const double u = sweep_random::uniform(3, "a.b", i, -1.0, 3.0);
    usum += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(mean == doctest::Approx(10.0).epsilon(0.005));  // 4.5 standard errors ≈ 0.064
  CHECK(sd == doctest::Approx(2.0).epsilon(0.03));
  CHECK(usum / n == doctest::Approx(1.0).epsilon(0.04));
  CHECK(umin >= -1.0);
  CHECK(umax < 3.0);
  CHECK(umin < -0.99);
  CHECK(umax > 2.99);
}

TEST_CASE("sweep: the portable logarithm agrees with std::log") {
  for (const double x : {1e-300, 1e-10, 0.001, 0.25, 0.5, 0.7071, 0.9999999, 1.0, 1.0000001, 2.0,
                         3.14159, 1e10, 1e300}) {
    CAPTURE(x);
    CHECK(sweep_random::portable_log(x) == doctest::Approx(std::log(x)).epsilon(1e-15));
  }
}

TEST_CASE("sweep: pinned draws (bit-reproducible across releases and platforms)") {
  // If this fails, the generator changed and every published monte_carlo sweep changes with it.
  CHECK(sweep_random::stream_seed(1, "pid.kp", 0) == 0x4e8acd198ea367aaULL);
  CHECK(sweep_random::uniform(1, "pid.kp", 0, 0.0, 1.0) == 0x1.16f28c0a12c54p-3);
  CHECK(sweep_random::normal(1, "stage.wn", 5, 0.0, 1.0) == -0x1.40fb1e81b26b8p-1);
  CHECK(sweep_random::normal(42, "stage.wn", 0, 2700.0, 50.0) == 0x1.4d362f4b90b76p+11);
}

TEST_CASE("sweep: errors name file:line:col and say how to fix them") {
  sweep_should_fail("[sweep]\nmode = \"gird\"\n\"pid.kp\" = [1.0]\n", "unknown sweep mode 'gird'",
                    1, "did you mean 'grid'?");
  sweep_should_fail("[sweep]\n\"pdi.kp\" = [1.0]\n", "no block named 'pdi'", 1,
                    "did you mean 'pid.kp'?");
  sweep_should_fail("[sweep]\n\"pid.kq\" = [1.0]\n", "has no parameter 'kq'", 1,
                    "did you mean 'pid.kp'?");
  sweep_should_fail("[sweep]\n\"pid.kp\" = 3.0\n", "must be a list of values or a range", 1,
                    "linspace");
  sweep_should_fail("[sweep]\n\"pid.kp\" = []\n", "empty list", 1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = [1.0, \"x\"]\n", "this value is a string", 1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0] }\n", "must be [first, last, n]",
                    1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0, 3.5] }\n",
                    "the count n must be a whole number", 1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = { logspace = [0.0, 2.0, 3] }\n", "same sign and not 0",
                    1, "not exponents");
  sweep_should_fail("[sweep]\n\"pid.kp\" = { linspaced = [1.0, 2.0, 3] }\n",
                    "unknown range 'linspaced'", 1, "did you mean 'linspace'?");
  sweep_should_fail("[sweep]\n\"pid.kp\" = { normal = [1.0, 0.1] }\n",
                    "needs mode = \"monte_carlo\"", 1);
  sweep_should_fail("[sweep]\nmode = \"monte_carlo\"\nruns = 3\n\"pid.kp\" = [1.0, 2.0]\n",
                    "draws every parameter at random", 3);
  sweep_should_fail("[sweep]\nmode = \"monte_carlo\"\n\"pid.kp\" = { uniform = [1.0, 2.0] }\n",
                    "needs 'runs'", 0);
  sweep_should_fail(
      "[sweep]\nmode = \"monte_carlo\"\nruns = 0\n\"pid.kp\" = { uniform = [1.0, 2.0] }\n",
      "'runs' must be a whole number", 2);
  sweep_should_fail(
      "[sweep]\nmode = \"monte_carlo\"\nruns = 2\n\"pid.kp\" = { normal = [1.0, -1.0] }\n",
      "standard deviation must not be negative", 3);
  sweep_should_fail("[sweep]\nruns = 5\n\"pid.kp\" = [1.0]\n", "'runs' applies only to", 1);
  sweep_should_fail("[sweep]\nseed = 5\n\"pid.kp\" = [1.0]\n", "'seed' applies only to", 1);
  sweep_should_fail("[sweep]\nmode = \"zip\"\n\"pid.kp\" = [1.0, 2.0]\n\"pid.kd\" = [1.0]\n",
                    "'pid.kd' has 1 values but 'pid.kp' has 2", 3, "same length");
  sweep_should_fail("[sweep]\nkp = [1.0]\n", "unknown key 'kp' in [sweep]", 1, "\"block.param\"");
  sweep_should_fail("[sweep]\nmode = \"grid\"\n", "names no parameter", 0);
  sweep_should_fail("[sweep]\n\"pid.name\" = [\"a\"]\n", "cannot be swept", 1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = [1.0]\npid.kp = [2.0]\n", "'pid.kp' is swept twice", 2);
  sweep_should_fail(
      "[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0, 1001] }\n"
      "\"pid.ki\" = { linspace = [1.0, 2.0, 1001] }\n",
      "more than 1000000 runs", 0);
}

TEST_CASE("sweep: a sweep of 10^12 runs is refused before it is expanded, naming both sizes") {
  // Two counts within the per-range limit whose grid is not: the product is in the message.
  sweep_should_fail(
      "[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0, 1000000] }\n"
      "\"pid.ki\" = { linspace = [1.0, 2.0, 1000000] }\n",
      "1000000 × 1000000 = 1e+12 runs, the limit is 1000000", 0, "split the sweep");
  sweep_should_fail("[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0, 1000000000000] }\n",
                    "between 1 and 1000000, got 1000000000000", 1);
  sweep_should_fail("[sweep]\n\"pid.kp\" = { linspace = [1.0, 2.0, 1e12] }\n",
                    "got a float (1e+12) (at most 1000000)", 1);
  sweep_should_fail(
      "[sweep]\nmode = \"monte_carlo\"\nruns = 1e12\n\"pid.kp\" = { uniform = [1.0, 2.0] }\n",
      "'runs' must be a whole number from 1 to 1000000, got a float (1e+12)", 2);
  sweep_should_fail(
      "[sweep]\nmode = \"monte_carlo\"\nruns = 1000000000000\n\"pid.kp\" = { uniform = [1.0, 2.0] "
      "}\n",
      "got 1000000000000", 2);
}

TEST_CASE("sweep: the first combination is checked like a scenario before anything runs") {
  try {
    (void)plan_sweep(kBase + "[sweep]\n\"pid.kp\" = [\"high\", \"low\"]\n", "t.toml");
    FAIL("no error");
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("run 0 of the sweep (pid.kp=\"high\")") != std::string::npos);
    CHECK(what.find("must be a number, got a string") != std::string::npos);
    CHECK(e.where().file == "--set pid.kp=\"high\"");
  }
}

TEST_CASE("sweep: a --set of a swept parameter is an error, other --set apply to every run") {
  const std::string text = kBase + "[sweep]\n\"pid.kp\" = [1.0, 2.0]\n";
  try {
    (void)plan_sweep(text, "t.toml", {"pid.kp=3"});
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK(std::string(e.what()).find("is swept and also set by --set pid.kp=3") !=
          std::string::npos);
    CHECK(e.where().line == kSweepLine + 1);
  }
  const SweepPlan p = plan_sweep(text, "t.toml", {"pid.kd=0.5"});
  CHECK(p.run_overrides(1) == std::vector<std::string>{"pid.kd=0.5", "pid.kp=2.0"});
}

TEST_CASE("sweep: a scenario without [sweep] is an error for the sweep") {
  try {
    (void)parse_sweep(kBase, "t.toml");
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK(std::string(e.what()).find("has no [sweep] table") != std::string::npos);
  }
  CHECK_FALSE(parse_scenario(kBase, "t.toml").has_sweep);
  CHECK(parse_scenario(kBase + "[sweep]\n\"pid.kp\" = [1.0]\n", "t.toml").has_sweep);
}

TEST_CASE("sweep: runs are shared round-robin between ranks") {
  CHECK(runs_of_rank(7, 0, 3) == std::vector<std::size_t>{0, 3, 6});
  CHECK(runs_of_rank(7, 1, 3) == std::vector<std::size_t>{1, 4});
  CHECK(runs_of_rank(7, 2, 3) == std::vector<std::size_t>{2, 5});
  CHECK(runs_of_rank(2, 3, 4).empty());
  std::set<std::size_t> all;
  for (int r = 0; r < 5; ++r) {
    for (auto i : runs_of_rank(23, r, 5)) CHECK(all.insert(i).second);
  }
  CHECK(all.size() == 23);
}

TEST_CASE("sweep: run records survive the trip through bytes bit for bit") {
  std::vector<RunRecord> in(3);
  in[0].index = 4;
  in[0].status = RunStatus::kCompleted;
  in[0].metrics = {{"err", "rms_error", 1.0 / 3.0, "m"}, {"err", "samples", 201, "1"}};
  in[0].t_reached = 0.2;
  in[0].wall_time = 0.001;
  in[0].steps = 1234;
  in[0].has_file = true;
  in[1].index = 9;
  in[1].status = RunStatus::kFailed;
  in[1].message = std::string("solver failed, with a \0 inside", 30);
  in[1].metrics = {{"err", "rms_error", std::nan(""), "m"}};
  in[2].index = 11;
  in[2].status = RunStatus::kNotRun;
  const auto out = deserialize_records(serialize_records(in));
  REQUIRE(out.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(out[i].index == in[i].index);
    CHECK(out[i].status == in[i].status);
    CHECK(out[i].message == in[i].message);
    CHECK(out[i].steps == in[i].steps);
    CHECK(out[i].has_file == in[i].has_file);
    CHECK(std::memcmp(&out[i].t_reached, &in[i].t_reached, sizeof(double)) == 0);
    REQUIRE(out[i].metrics.size() == in[i].metrics.size());
    for (std::size_t k = 0; k < in[i].metrics.size(); ++k) {
      CHECK(out[i].metrics[k].block == in[i].metrics[k].block);
      CHECK(out[i].metrics[k].name == in[i].metrics[k].name);
      CHECK(out[i].metrics[k].unit == in[i].metrics[k].unit);
      CHECK(std::memcmp(&out[i].metrics[k].value, &in[i].metrics[k].value, sizeof(double)) == 0);
    }
  }
  CHECK_THROWS_AS(deserialize_records(serialize_records(in).substr(0, 20)), Error);
  CHECK(deserialize_records(serialize_records({})).empty());
}

TEST_CASE("sweep: strings and lists are swept as TOML values, the summary keeps their text") {
  const SweepPlan p = plan_sweep(kBase +
                                     "[sweep]\n\"pid.discretisation\" = "
                                     "[\"backward_euler\", \"trapezoidal\"]\n",
                                 "t.toml");
  REQUIRE(p.size() == 2);
  CHECK(p.spec.overrides(1) == std::vector<std::string>{"pid.discretisation=\"trapezoidal\""});
  std::vector<RunRecord> runs(2);
  runs[1].index = 1;
  const SummaryTable t = summary_table(p, runs);
  const auto& col = t.columns[2];
  CHECK(col.name == "pid.discretisation");
  CHECK_FALSE(col.numeric);
  CHECK(col.texts == std::vector<std::string>{"backward_euler", "trapezoidal"});

  // A list-valued parameter (here without checking it against a scenario).
  const std::string text = kBase + "[sweep]\n\"adc.range\" = [[0.0, 6e-5], [0, 1e-4]]\n";
  const SweepSpec s = parse_sweep(text, "t.toml");
  REQUIRE(s.size() == 2);
  CHECK(s.overrides(0) == std::vector<std::string>{"adc.range=[0.0, 6e-05]"});
  CHECK(s.overrides(1) == std::vector<std::string>{"adc.range=[0, 1e-04]"});
}

TEST_CASE("sweep: the runs' values are ParamValues, their text the overrides'") {
  const std::string text = kBase +
                           "[sweep]\nmode = \"zip\"\n\"pid.kp\" = [2e5, 3]\n"
                           "\"pid.discretisation\" = [\"backward_euler\", \"trapezoidal\"]\n"
                           "\"adc.range\" = [[0, 6e-5], [[1, 2], [3, 4]]]\n"
                           "\"adc.bits\" = [[1, \"a\"], [true]]\n";
  const SweepSpec s = parse_sweep(text, "t.toml");
  REQUIRE(s.size() == 2);
  const std::vector<ParameterSetting> run0 = s.settings(0);
  const std::vector<ParameterSetting> run1 = s.settings(1);
  REQUIRE(run0.size() == 4);
  for (std::size_t j = 0; j < run0.size(); ++j) {
    CHECK(run0[j].target == s.parameters[j].name);
    CHECK(run0[j].text == s.overrides(0)[j]);
    CHECK(run1[j].text == s.overrides(1)[j]);
  }
  REQUIRE(run0[0].value);
  CHECK(std::get<double>(*run0[0].value) == 2e5);
  CHECK(std::get<std::int64_t>(*run1[0].value) == 3);  // an integer stays one: the reader
                                                       // converts it for the parameter's kind
  CHECK(std::get<std::string>(*run1[1].value) == "trapezoidal");
  // A list of numbers (an integer read as the loader reads it into a list: a double), rows.
  CHECK(std::get<std::vector<double>>(*run0[2].value) == std::vector<double>{0.0, 6e-5});
  const auto& m = std::get<Eigen::MatrixXd>(*run1[2].value);
  REQUIRE(m.rows() == 2);
  REQUIRE(m.cols() == 2);
  CHECK(m(1, 0) == 3.0);
  // Lists no ParamValue holds travel as their text (then read as --set reads it).
  CHECK_FALSE(run0[3].value);
  CHECK_FALSE(run1[3].value);
  CHECK(run0[3].text == "adc.bits=[1, \"a\"]");
}

TEST_CASE("sweep: a --set given to a sweep is parsed once into a ParameterSetting") {
  const ParameterSetting kp = parse_setting("pid.kp=3e5");
  CHECK(kp.target == "pid.kp");
  CHECK(kp.text == "pid.kp=3e5");
  REQUIRE(kp.value);
  CHECK(std::get<double>(*kp.value) == 3e5);
  CHECK(std::get<std::int64_t>(*parse_setting("adc.bits=12").value) == 12);
  CHECK(std::get<std::string>(*parse_setting("solver.method=erk").value) == "erk");  // bare word
  CHECK(std::get<std::string>(*parse_setting("log.file=\"a=b.h5\"").value) == "a=b.h5");
  CHECK_FALSE(parse_setting("pid.kp").value);  // no value: applied (and refused) as its text
  CHECK_FALSE(parse_setting("x_axis.set={ \"pid.kp\" = 1.0 }").value);  // a table: its text
}
