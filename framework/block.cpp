#include "framework/block.hpp"

namespace piezosim {

BlockDescription& BlockDescription::input(std::string name, int width, std::string unit,
                                          std::string doc, bool feedthrough) {
  inputs.push_back({std::move(name), width, std::move(unit), std::move(doc), feedthrough, false});
  return *this;
}

BlockDescription& BlockDescription::output(std::string name, int width, std::string unit,
                                           std::string doc) {
  outputs.push_back({std::move(name), width, std::move(unit), std::move(doc), false, false});
  return *this;
}

BlockDescription& BlockDescription::variadic_input(std::string pattern, std::string unit,
                                                   std::string doc, bool feedthrough) {
  inputs.push_back(
      {std::move(pattern), kInferredWidth, std::move(unit), std::move(doc), feedthrough, true});
  return *this;
}

BlockDescription& BlockDescription::variadic_output(std::string pattern, std::string unit,
                                                    std::string doc) {
  outputs.push_back(
      {std::move(pattern), kInferredWidth, std::move(unit), std::move(doc), false, true});
  return *this;
}

BlockDescription& BlockDescription::param(ParamSpec spec) {
  params.push_back(std::move(spec));
  return *this;
}

BlockDescription& BlockDescription::plot_as(std::string kind) {
  plot = std::move(kind);
  return *this;
}

const ParamSpec* BlockDescription::find_param(const std::string& name) const {
  for (const auto& p : params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

Block::Block(const BlockArgs& args) : name_(args.name), description_(args.description) {
  for (const auto& p : description_->inputs) {
    if (!p.declared_by_block) declare_input(p.name, p.width, p.unit, p.feedthrough);
  }
  for (const auto& p : description_->outputs) {
    if (!p.declared_by_block) declare_output(p.name, p.width, p.unit);
  }
}

void Block::finalize_widths() {
  int inferred = kInferredWidth;
  for (const auto& in : inputs_) {
    if (inferred == kInferredWidth) inferred = in.width;
  }
  for (auto& out : outputs_) {
    if (out.width == kInferredWidth) {
      if (inferred == kInferredWidth) {
        throw ParameterError(out.name, "the width of output '" + out.name +
                                           "' cannot be inferred: the block has no inputs");
      }
      out.width = inferred;
    }
  }
}

int Block::declare_input(std::string name, int width, std::string unit, bool feedthrough) {
  inputs_.push_back({std::move(name), width, feedthrough, std::move(unit), nullptr});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::declare_output(std::string name, int width, std::string unit) {
  outputs_.push_back({std::move(name), width, std::move(unit), nullptr});
  return static_cast<int>(outputs_.size()) - 1;
}

void Block::declare_zero_crossings(int count, std::vector<int> directions) {
  zero_crossing_count_ = count;
  if (directions.empty()) directions.assign(static_cast<std::size_t>(count), 0);
  zero_crossing_directions_ = std::move(directions);
}

int Block::find_input(const std::string& port) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].name == port) return static_cast<int>(i);
  }
  return -1;
}

int Block::find_output(const std::string& port) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == port) return static_cast<int>(i);
  }
  return -1;
}

std::string Block::numbered_port(const char* stem, std::size_t number) {
  // Out of line: GCC 12 warns falsely (-Wrestrict, PR 105329) on "u" + std::to_string(i)
  // inlined into a constructor.
  std::string name = stem;
  name += std::to_string(number);
  return name;
}

}  // namespace piezosim
