#include "framework/block_factory.hpp"

namespace piezosim {

namespace {

// Brings a value into the representation its kind promises (an integer where a number is
// declared, a number where a period or matrix is declared), or throws if it cannot.
ParamValue coerce(const ParamSpec& spec, const ParamValue& v) {
  const auto fail = [&]() -> ParamValue {
    throw ParameterError(spec.name, std::string("expected a ") + kind_name(spec.kind));
  };
  switch (spec.kind) {
    case ParamKind::kNumber:
      if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
      if (std::holds_alternative<double>(v)) return v;
      return fail();
    case ParamKind::kPeriod: {
      if (std::holds_alternative<Rational>(v)) return v;
      double d = 0;
      if (const auto* i = std::get_if<std::int64_t>(&v)) {
        d = static_cast<double>(*i);
      } else if (const auto* x = std::get_if<double>(&v)) {
        d = *x;
      } else if (const auto* s = std::get_if<std::string>(&v)) {
        if (auto r = Rational::parse(*s)) return *r;
        throw ParameterError(spec.name, "\"" + *s + "\" is not a time",
                             "write a number (50e-6) or an exact fraction (\"1/3000\")");
      } else {
        return fail();
      }
      if (auto r = Rational::from_double(d)) return *r;
      throw ParameterError(spec.name, "must be a finite, non-negative time");
    }
    case ParamKind::kMatrix: {
      if (std::holds_alternative<Eigen::MatrixXd>(v)) return v;
      if (const auto* x = std::get_if<double>(&v)) return Eigen::MatrixXd::Constant(1, 1, *x);
      if (const auto* i = std::get_if<std::int64_t>(&v)) {
        return Eigen::MatrixXd::Constant(1, 1, static_cast<double>(*i));
      }
      if (const auto* row = std::get_if<std::vector<double>>(&v)) {
        Eigen::MatrixXd m(1, static_cast<Eigen::Index>(row->size()));
        for (std::size_t k = 0; k < row->size(); ++k)
          m(0, static_cast<Eigen::Index>(k)) = (*row)[k];
        return m;
      }
      return fail();
    }
    case ParamKind::kInteger:
      if (std::holds_alternative<std::int64_t>(v)) return v;
      return fail();
    case ParamKind::kBool:
      if (std::holds_alternative<bool>(v)) return v;
      return fail();
    case ParamKind::kString:
      if (std::holds_alternative<std::string>(v)) return v;
      return fail();
    case ParamKind::kNumberList:
      if (std::holds_alternative<std::vector<double>>(v)) return v;
      return fail();
    case ParamKind::kStringList:
      if (std::holds_alternative<std::vector<std::string>>(v)) return v;
      return fail();
  }
  return fail();
}

}  // namespace

std::unique_ptr<Block> make_block(const std::string& type, const std::string& name,
                                  Parameters& params) {
  const BlockRegistry::Entry* entry = BlockRegistry::instance().find(type);
  if (entry == nullptr) throw Error("unknown block type '" + type + "'");
  const BlockDescription& desc = entry->description;
  for (const auto& [pname, value] : params.all()) {
    if (desc.find_param(pname) == nullptr) {
      throw ParameterError(pname, "is not a parameter of " + type);
    }
  }
  for (const ParamSpec& spec : desc.params) {
    if (!params.has(spec.name)) {
      if (spec.is_required) {
        throw ParameterError(spec.name, "is required by " + type + " but missing",
                             "add `" + spec.name + " = …` (" + spec.doc + ")");
      }
      if (spec.default_value) params.set(spec.name, coerce(spec, *spec.default_value));
      continue;
    }
    const SourceLocation where = params.location(spec.name);
    ParamValue value = coerce(spec, params.all().at(spec.name).first);
    const std::string problem = range_violation(spec, value);
    params.set(spec.name, std::move(value), where);
    if (!problem.empty()) throw ParameterError(spec.name, problem);
  }
  BlockArgs args{name, &desc, &params};
  return entry->factory(args);
}

}  // namespace piezosim
