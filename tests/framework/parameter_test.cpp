#include "framework/parameter.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using piezosim::kind_name;
using piezosim::Param;
using piezosim::ParameterError;
using piezosim::Parameters;
using piezosim::ParamKind;
using piezosim::ParamSpec;
using piezosim::ParamValue;
using piezosim::range_violation;
using piezosim::Rational;
using piezosim::to_toml_text;

namespace {
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST_CASE("Param factories set the kind, and the unit where the kind has one") {
  const ParamSpec wn = Param::number("wn", "rad/s", "natural frequency");
  CHECK(wn.name == "wn");
  CHECK(wn.kind == ParamKind::kNumber);
  CHECK(wn.unit == "rad/s");
  CHECK(wn.doc == "natural frequency");
  CHECK_FALSE(wn.is_required);
  CHECK(Param::integer("n", "1", "").kind == ParamKind::kInteger);
  CHECK(Param::boolean("on", "").unit.empty());
  CHECK(Param::strings("names", "").kind == ParamKind::kStringList);
  CHECK(Param::matrix("A", "1/s", "").kind == ParamKind::kMatrix);
  const ParamSpec dt = Param::period("dt", "sample period");
  CHECK(dt.kind == ParamKind::kPeriod);
  CHECK(dt.unit == "s");
}

TEST_CASE("kind_name: the words messages and docs use") {
  CHECK(std::string(kind_name(ParamKind::kNumber)) == "number");
  CHECK(std::string(kind_name(ParamKind::kInteger)) == "integer");
  CHECK(std::string(kind_name(ParamKind::kBool)) == "boolean");
  CHECK(std::string(kind_name(ParamKind::kString)) == "string");
  CHECK(std::string(kind_name(ParamKind::kNumberList)) == "list of numbers");
  CHECK(std::string(kind_name(ParamKind::kMatrix)) == "matrix (number, list, or list of rows)");
  CHECK(std::string(kind_name(ParamKind::kStringList)) == "list of strings");
  CHECK(std::string(kind_name(ParamKind::kPeriod)) == "time (number or \"p/q\" string)");
}

TEST_CASE("ParamSpec::range_text and default_text") {
  CHECK(Param::number("k", "", "").range_text().empty());
  CHECK(Param::number("k", "", "").positive().range_text() == "> 0.0");
  CHECK(Param::number("k", "", "").non_negative().range_text() == ">= 0.0");
  CHECK(Param::number("k", "", "").below(2.5).range_text() == "< 2.5");
  CHECK(Param::number("k", "", "").at_most(3).range_text() == "<= 3.0");
  CHECK(Param::number("k", "", "").at_least(0).at_most(1).range_text() == "[0.0, 1.0]");
  CHECK(Param::number("k", "", "").positive().below(1).range_text() == "(0.0, 1.0)");
  CHECK(Param::numbers("c", "", "").of_length(3).range_text() == "3 values");
  CHECK(Param::numbers("c", "", "").positive().of_length(2).range_text() == "> 0.0, 2 values");
  CHECK(Param::string("m", "").one_of({"a", "b"}).range_text() == "one of: a, b");

  CHECK(Param::number("k", "", "").required().default_text() == "required");
  CHECK(Param::number("k", "", "").default_text() == "(none)");
  CHECK(Param::number("k", "", "").defaults_to(2.0).default_text() == "2.0");
  CHECK(Param::string("m", "").defaults_to(std::string("a")).default_text() == "\"a\"");
}

TEST_CASE("range_violation: numbers, integers and periods against the range") {
  const ParamSpec positive = Param::number("k", "", "").positive();
  CHECK(range_violation(positive, 1.0).empty());
  CHECK(range_violation(positive, 0.0) == "must be > 0.0, got 0.0");
  CHECK(range_violation(positive, -1.5) == "must be > 0.0, got -1.5");
  CHECK(range_violation(positive, std::int64_t{-3}) == "must be > 0.0, got -3.0");
  const ParamSpec unit_interval = Param::number("a", "", "").at_least(0).at_most(1);
  CHECK(range_violation(unit_interval, 1.0).empty());
  CHECK(range_violation(unit_interval, 0.0).empty());
  CHECK(range_violation(unit_interval, 1.25) == "must be [0.0, 1.0], got 1.25");
  CHECK(range_violation(Param::number("x", "", ""), kNaN) == "must be a finite number, got nan");
  CHECK(range_violation(Param::number("x", "", ""), kInf) == "must be a finite number, got inf");

  const ParamSpec dt = Param::period("dt", "").positive();
  CHECK(range_violation(dt, Rational{1, 3000}).empty());
  CHECK(range_violation(dt, Rational{0, 1}) == "must be a positive time, got 0");
}

TEST_CASE("range_violation: an infinite default means no limit, other infinities are refused") {
  const ParamSpec u_max = Param::number("u_max", "V", "").defaults_to(kInf);
  CHECK(range_violation(u_max, kInf).empty());
  CHECK(range_violation(u_max, 5.0).empty());
  CHECK(range_violation(u_max, -kInf) ==
        "must be a finite number or inf (no limit, the default), got -inf");
  CHECK(range_violation(u_max, kNaN) ==
        "must be a finite number or inf (no limit, the default), got nan");
}

TEST_CASE("range_violation: a spec that admits infinity takes inf within its range, never NaN") {
  const ParamSpec upper = Param::number("upper", "", "").admits_infinity();
  CHECK(range_violation(upper, kInf).empty());
  CHECK(range_violation(upper, 3.0).empty());
  CHECK(range_violation(upper, -kInf) == "must be a finite number or inf (no limit), got -inf");
  CHECK(range_violation(upper, kNaN) == "must be a finite number or inf (no limit), got nan");
  const ParamSpec lower = Param::number("lower", "", "").admits_minus_infinity();
  CHECK(range_violation(lower, -kInf).empty());
  CHECK(range_violation(lower, kInf) == "must be a finite number or -inf (no limit), got inf");
  const ParamSpec both = Param::number("b", "", "").admits_infinity().admits_minus_infinity();
  CHECK(range_violation(both, kInf).empty());
  CHECK(range_violation(both, -kInf).empty());
  CHECK(range_violation(both, kNaN) ==
        "must be a finite number or inf or -inf (no limit), got nan");
  // The range still applies: a positive rate admits inf, and -inf stays out of range.
  const ParamSpec rate = Param::number("rising", "/s", "").positive().admits_infinity();
  CHECK(range_violation(rate, kInf).empty());
  CHECK(range_violation(rate, 0.0) == "must be > 0.0 or inf, got 0.0");
  const ParamSpec span = Param::numbers("range", "", "").admits_infinity().admits_minus_infinity();
  CHECK(range_violation(span, std::vector<double>{-kInf, 10.0}).empty());
  CHECK(range_violation(span, std::vector<double>{0.0, kNaN}) ==
        "element 1 must be a finite number or inf or -inf (no limit), got nan");
}

TEST_CASE("range_text names the infinities a spec admits") {
  CHECK(Param::number("u", "", "").admits_infinity().range_text() == "finite or inf");
  CHECK(Param::number("l", "", "").admits_minus_infinity().range_text() == "finite or -inf");
  CHECK(Param::number("b", "", "").admits_infinity().admits_minus_infinity().range_text() ==
        "finite or ±inf");
  CHECK(Param::number("r", "", "").positive().admits_infinity().range_text() == "> 0.0 or inf");
  // A bounded range leaves no room for infinity: nothing to add.
  CHECK(Param::number("k", "", "").at_most(1).admits_infinity().range_text() == "<= 1.0");
}

TEST_CASE("range_violation: lists, matrices, strings and their lengths") {
  const ParamSpec three = Param::numbers("c", "", "").of_length(3);
  CHECK(range_violation(three, std::vector<double>{1, 2, 3}).empty());
  CHECK(range_violation(three, std::vector<double>{1, 2}) == "must have 3 values, got 2");
  const ParamSpec positive_list = Param::numbers("c", "", "").positive().non_empty();
  CHECK(range_violation(positive_list, std::vector<double>{}) == "must not be empty");
  CHECK(range_violation(positive_list, std::vector<double>{1, -2}) ==
        "element 1 must be > 0.0, got -2.0");
  CHECK(range_violation(Param::numbers("c", "", ""), std::vector<double>{}).empty());

  Eigen::MatrixXd m(2, 2);
  m << 1, 2, kNaN, 4;
  CHECK(range_violation(Param::matrix("A", "", ""), m) ==
        "entry (1, 0) must be a finite number, got nan");
  CHECK(range_violation(Param::matrix("A", "", "").non_empty(), Eigen::MatrixXd(0, 0)) ==
        "must not be empty");

  const ParamSpec mode = Param::string("mode", "").one_of({"a", "b"});
  CHECK(range_violation(mode, std::string("b")).empty());
  CHECK(range_violation(mode, std::string("c")) == "must be one of: a, b, got \"c\"");
  CHECK(range_violation(Param::string("free", ""), std::string("anything")).empty());
  const ParamSpec modes = Param::strings("modes", "").one_of({"a", "b"}).non_empty();
  CHECK(range_violation(modes, std::vector<std::string>{"a", "x"}) ==
        "must be one of: a, b, got \"x\"");
  CHECK(range_violation(modes, std::vector<std::string>{}) == "must not be empty");
}

TEST_CASE("to_toml_text writes values that read back as the same TOML kind") {
  CHECK(to_toml_text(1.0) == "1.0");
  CHECK(to_toml_text(-2.5) == "-2.5");
  CHECK(to_toml_text(0.1) == "0.10000000000000001");  // 17 digits: round-trips
  CHECK(to_toml_text(1e-6) == "9.9999999999999995e-07");
  CHECK(to_toml_text(kInf) == "inf");
  CHECK(to_toml_text(-kInf) == "-inf");
  CHECK(to_toml_text(std::int64_t{42}) == "42");
  CHECK(to_toml_text(true) == "true");
  CHECK(to_toml_text(false) == "false");
  CHECK(to_toml_text(std::string("a\"b\\c")) == "\"a\\\"b\\\\c\"");
  CHECK(to_toml_text(std::vector<double>{1, 2.5}) == "[1.0, 2.5]");
  CHECK(to_toml_text(std::vector<std::string>{"x", "y"}) == "[\"x\", \"y\"]");
  CHECK(to_toml_text(Eigen::MatrixXd::Constant(1, 1, 3.0)) == "3.0");
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  CHECK(to_toml_text(m) == "[[1.0, 2.0], [3.0, 4.0]]");
  CHECK(to_toml_text(Rational{1, 3000}) == "\"1/3000\"");
  CHECK(to_toml_text(Rational{2, 1}) == "2.0");
}

TEST_CASE("Parameters: typed reads, their conversions and their error messages") {
  Parameters p;
  p.set("k", 2.5, {"s.toml", 4, 3});
  p.set("n", std::int64_t{7});
  p.set("dt", Rational{1, 4});
  p.set("mode", std::string("fast"));
  CHECK(p.has("k"));
  CHECK_FALSE(p.has("missing"));
  CHECK(p.number("k") == 2.5);
  CHECK(p.integer("n") == 7);
  CHECK(p.number("n") == 7.0);    // an integer reads as a number
  CHECK(p.number("dt") == 0.25);  // so does an exact time
  CHECK(p.period("dt") == Rational{1, 4});
  CHECK(p.string("mode") == "fast");
  CHECK(p.location("k").str() == "s.toml:4:3");
  CHECK(p.location("n").str() == "<scenario>");
  CHECK(p.location("missing").str() == "<scenario>");
  CHECK(p.all().size() == 4);

  CHECK_THROWS_WITH_AS(p.number("missing"), "missing: parameter has no value", ParameterError);
  try {
    (void)p.number("missing");
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "missing");
    CHECK(e.hint() == "set 'missing' in the block");
  }
  CHECK_THROWS_WITH_AS(p.integer("k"), "k: internal: parameter read with the wrong kind",
                       ParameterError);
  CHECK_THROWS_WITH_AS(p.string("n"), "n: internal: parameter read with the wrong kind",
                       ParameterError);

  p.set("k", 3.0);  // set again replaces value and location
  CHECK(p.number("k") == 3.0);
  CHECK(p.location("k").str() == "<scenario>");
}
