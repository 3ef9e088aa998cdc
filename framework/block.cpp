#include "framework/block.hpp"

#include <algorithm>
#include <stdexcept>

namespace piezosim {

BlockDescription& BlockDescription::input(std::string name, int width, std::string unit,
                                          std::string doc, bool feedthrough) {
  PortSpec p;
  p.name = std::move(name);
  p.width = width;
  p.unit = std::move(unit);
  p.doc = std::move(doc);
  p.feedthrough = feedthrough;
  inputs.push_back(std::move(p));
  return *this;
}

BlockDescription& BlockDescription::optional_input(std::string name, int width, std::string unit,
                                                   std::string doc, double default_value,
                                                   bool feedthrough) {
  input(std::move(name), width, std::move(unit), std::move(doc), feedthrough);
  inputs.back().optional = true;
  inputs.back().default_value = default_value;
  return *this;
}

BlockDescription& BlockDescription::output(std::string name, int width, std::string unit,
                                           std::string doc) {
  PortSpec p;
  p.name = std::move(name);
  p.width = width;
  p.unit = std::move(unit);
  p.doc = std::move(doc);
  p.feedthrough = false;
  outputs.push_back(std::move(p));
  return *this;
}

BlockDescription& BlockDescription::reads(std::vector<std::string> read_inputs) {
  // A description is built once, at registration: a wrong one is the block author's mistake.
  if (outputs.empty()) {
    throw std::logic_error(type + ": reads() applies to the output declared last; declare one");
  }
  for (const auto& name : read_inputs) {
    const bool known = std::any_of(inputs.begin(), inputs.end(),
                                   [&](const PortSpec& in) { return in.name == name; });
    if (!known) {
      throw std::logic_error(type + ": output '" + outputs.back().name + "' reads input '" + name +
                             "', which the description does not declare before it");
    }
  }
  outputs.back().reads = std::move(read_inputs);
  outputs.back().reads_declared = true;
  return *this;
}

BlockDescription& BlockDescription::variadic_input(std::string pattern, std::string unit,
                                                   std::string doc, bool feedthrough) {
  input(std::move(pattern), kInferredWidth, std::move(unit), std::move(doc), feedthrough);
  inputs.back().declared_by_block = true;
  return *this;
}

BlockDescription& BlockDescription::variadic_output(std::string pattern, std::string unit,
                                                    std::string doc) {
  output(std::move(pattern), kInferredWidth, std::move(unit), std::move(doc));
  outputs.back().declared_by_block = true;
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
    if (p.declared_by_block) continue;
    if (p.optional) {
      declare_optional_input(p.name, p.width, p.unit, p.default_value, p.feedthrough);
    } else {
      declare_input(p.name, p.width, p.unit, p.feedthrough);
    }
  }
  for (const auto& p : description_->outputs) {
    if (p.declared_by_block) continue;
    const int port = declare_output(p.name, p.width, p.unit);
    if (!p.reads_declared) continue;
    std::vector<int> read_ports;
    for (const auto& name : p.reads) {
      const int in = find_input(name);
      if (in < 0) {
        throw std::logic_error(type() + ": output '" + p.name + "' reads input '" + name +
                               "', which the constructor declares: use declare_output_reads");
      }
      read_ports.push_back(in);
    }
    declare_output_reads(port, std::move(read_ports));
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

int Block::declare_optional_input(std::string name, int width, std::string unit,
                                  double default_value, bool feedthrough) {
  const int port = declare_input(std::move(name), width, std::move(unit), feedthrough);
  inputs_.back().optional = true;
  inputs_.back().default_value = default_value;
  return port;
}

int Block::declare_output(std::string name, int width, std::string unit) {
  OutputPort port;
  port.name = std::move(name);
  port.width = width;
  port.unit = std::move(unit);
  outputs_.push_back(std::move(port));
  return static_cast<int>(outputs_.size()) - 1;
}

void Block::declare_output_reads(int output, std::vector<int> read_inputs) {
  for (const int in : read_inputs) {
    if (in < 0 || in >= static_cast<int>(inputs_.size())) {
      throw std::logic_error(
          type() + ": output '" + outputs_.at(static_cast<std::size_t>(output)).name +
          "' reads input port " + std::to_string(in) + ", which is not declared");
    }
  }
  std::sort(read_inputs.begin(), read_inputs.end());
  read_inputs.erase(std::unique(read_inputs.begin(), read_inputs.end()), read_inputs.end());
  OutputPort& port = outputs_.at(static_cast<std::size_t>(output));
  port.reads = std::move(read_inputs);
  port.reads_declared = true;
}

bool Block::output_reads(int output, int input) const {
  const InputPort& in = inputs_[static_cast<std::size_t>(input)];
  if (!in.feedthrough) return false;
  const OutputPort& out = outputs_[static_cast<std::size_t>(output)];
  return !out.reads_declared || std::binary_search(out.reads.begin(), out.reads.end(), input);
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
