// SweepValue and SweepSpec: the values of a sweep as overrides and as text; see spec.hpp.
#include "framework/sweep/spec.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "framework/sweep/toml_text.hpp"

namespace piezosim {

using internal::toml_quote;

std::string exact_number_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  std::string s(buf, res.ptr);
  // A float stays a float in TOML ("300.0", not the integer "300"), as Python's repr writes it.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

SweepValue SweepValue::of(double v) {
  SweepValue s;
  s.kind = Kind::kNumber;
  s.number = v;
  return s;
}

SweepValue SweepValue::of_integer(std::int64_t v) {
  SweepValue s;
  s.kind = Kind::kInteger;
  s.integer = v;
  s.number = static_cast<double>(v);
  return s;
}

std::string SweepValue::toml() const {
  switch (kind) {
    case Kind::kNumber:
      return exact_number_text(number);
    case Kind::kInteger:
      return std::to_string(integer);
    case Kind::kBool:
      return integer != 0 ? "true" : "false";
    case Kind::kString:
      return toml_quote(text);
    case Kind::kOther:
      return text;
  }
  return text;
}

std::string SweepValue::display() const { return kind == Kind::kString ? text : toml(); }

bool SweepValue::operator==(const SweepValue& o) const {
  if (kind != o.kind) return false;
  switch (kind) {
    case Kind::kNumber:
      // Bit for bit on purpose: -0.0 and 0.0 are different swept values, NaN equals itself.
      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
      return std::memcmp(&number, &o.number, sizeof number) == 0;
    case Kind::kInteger:
    case Kind::kBool:
      return integer == o.integer;
    default:
      return text == o.text;
  }
}

std::optional<ParamValue> SweepValue::param_value() const {
  switch (kind) {
    case Kind::kNumber:
      return ParamValue(number);
    case Kind::kInteger:
      return ParamValue(integer);
    case Kind::kBool:
      return ParamValue(integer != 0);
    case Kind::kString:
      return ParamValue(text);
    case Kind::kOther:
      break;
  }
  if (list == nullptr) return std::nullopt;
  return *list;
}

std::vector<ParameterSetting> SweepSpec::settings(std::size_t i) const {
  std::vector<ParameterSetting> out;
  out.reserve(parameters.size());
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const SweepParameter& p = parameters[j];
    const SweepValue& v = values[i][j];
    // Settings are read like --set (from the current directory); a path written in the
    // scenario's [sweep] is the scenario's, like one written in the block.
    if (!p.file_folder.empty() && v.kind == SweepValue::Kind::kString && !v.text.empty() &&
        std::filesystem::path(v.text).is_relative()) {
      SweepValue resolved = v;
      resolved.text = (std::filesystem::path(p.file_folder) / v.text).lexically_normal().string();
      out.push_back({p.name, resolved.param_value(), p.name + "=" + resolved.toml()});
      continue;
    }
    out.push_back({p.name, v.param_value(), p.name + "=" + v.toml()});
  }
  return out;
}

std::vector<std::string> SweepSpec::overrides(std::size_t i) const {
  std::vector<std::string> out;
  out.reserve(parameters.size());
  for (auto& s : settings(i)) out.push_back(std::move(s.text));
  return out;
}

const char* mode_name(SweepSpec::Mode mode) {
  switch (mode) {
    case SweepSpec::Mode::kGrid:
      return "grid";
    case SweepSpec::Mode::kZip:
      return "zip";
    case SweepSpec::Mode::kMonteCarlo:
      return "monte_carlo";
  }
  return "grid";
}

}  // namespace piezosim
