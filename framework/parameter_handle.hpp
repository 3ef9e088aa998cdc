// A block's parameter declared once and used twice by name-free handles: a block file writes
//   const NumberParam kKp = Param::number("kp", "", "proportional gain").defaults_to(0.0);
// at namespace scope, lists it in its description with `.param(kKp)` and reads it in its
// constructor with `kKp.read(args)` — so the name, kind, unit and default are typed once, and
// a handle of the wrong kind fails at load time instead of at the first scenario using it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "framework/block.hpp"
#include "framework/error.hpp"
#include "framework/parameter.hpp"

namespace piezosim {

/// The ParamSpec of a parameter whose value is a T (double for Param::number, Rational for
/// Param::period, …). Being a ParamSpec, it goes into a description as it is.
template <class T>
class ParamHandle : public ParamSpec {
 public:
  /// Implicit, so that a Param:: factory chain initialises a handle of its kind.
  ParamHandle(ParamSpec spec) : ParamSpec(std::move(spec)) {  // NOLINT(google-explicit-*)
    if (kind != kind_of()) {
      throw std::logic_error("parameter '" + name + "' is a " + kind_name(kind) +
                             ", but its handle holds a " + kind_name(kind_of()));
    }
  }

  /// The value of one block instance (validated and defaulted by the loader).
  decltype(auto) read(const Parameters& params) const {
    if constexpr (std::is_same_v<T, double>) {
      return params.number(name);
    } else if constexpr (std::is_same_v<T, std::int64_t>) {
      return params.integer(name);
    } else if constexpr (std::is_same_v<T, bool>) {
      return params.boolean(name);
    } else if constexpr (std::is_same_v<T, std::string>) {
      return params.string(name);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      return params.numbers(name);
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      return params.matrix(name);
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      return params.strings(name);
    } else {
      static_assert(std::is_same_v<T, Rational>);
      return params.period(name);
    }
  }
  decltype(auto) read(const BlockArgs& args) const { return read(*args.params); }
  /// Whether an optional parameter without a default was given.
  bool given(const BlockArgs& args) const { return args.params->has(name); }
  /// A bad value of this parameter (the loader adds the file, line and block): the name comes
  /// from the declaration, so a message cannot name another parameter.
  ParameterError error(std::string what, std::string hint = {}) const {
    return ParameterError(name, std::move(what), std::move(hint));
  }

 private:
  static constexpr ParamKind kind_of() {
    if constexpr (std::is_same_v<T, double>) return ParamKind::kNumber;
    if constexpr (std::is_same_v<T, std::int64_t>) return ParamKind::kInteger;
    if constexpr (std::is_same_v<T, bool>) return ParamKind::kBool;
    if constexpr (std::is_same_v<T, std::string>) return ParamKind::kString;
    if constexpr (std::is_same_v<T, std::vector<double>>) return ParamKind::kNumberList;
    if constexpr (std::is_same_v<T, Eigen::MatrixXd>) return ParamKind::kMatrix;
    if constexpr (std::is_same_v<T, std::vector<std::string>>) return ParamKind::kStringList;
    return ParamKind::kPeriod;
  }
};

using NumberParam = ParamHandle<double>;
using IntegerParam = ParamHandle<std::int64_t>;
using BoolParam = ParamHandle<bool>;
using StringParam = ParamHandle<std::string>;
using NumbersParam = ParamHandle<std::vector<double>>;
using MatrixParam = ParamHandle<Eigen::MatrixXd>;
using StringsParam = ParamHandle<std::vector<std::string>>;
using PeriodParam = ParamHandle<Rational>;

/// The two parameters of a block that runs at the hits t = offset + k·period: `period`
/// (required) and `offset` (default 0), declared once so that every discrete block documents
/// and checks them alike.
inline const PeriodParam& sample_period_param() {
  static const PeriodParam kPeriod =
      Param::period("period", "sample period T").positive().required();
  return kPeriod;
}
inline const PeriodParam& first_hit_offset_param() {
  static const PeriodParam kOffset =
      Param::period("offset", "time of the first hit").non_negative().defaults_to(Rational{0, 1});
  return kOffset;
}

}  // namespace piezosim
