#include "framework/block_docs.hpp"

#include <algorithm>
#include <sstream>

#include "framework/registry.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

namespace {

std::string width_text(const PortSpec& p) {
  if (p.width == kInferredWidth) return "inferred";
  return std::to_string(p.width);
}

/// "reads r, y" / "reads no input" for an output that declares what it reads, else "".
std::string reads_text(const PortSpec& p) {
  if (!p.reads_declared) return {};
  if (p.reads.empty()) return "reads no input";
  std::string s = "reads ";
  for (std::size_t i = 0; i < p.reads.size(); ++i) s += (i ? ", " : "") + p.reads[i];
  return s;
}

/// "optional, default 0.0" for an optional input, else "".
std::string optional_text(const PortSpec& p) {
  if (!p.optional) return {};
  return "optional, default " + to_toml_text(p.default_value);
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string block_list_text() {
  std::ostringstream os;
  std::size_t w = 0;
  const auto entries = BlockRegistry::instance().sorted();
  for (const auto* e : entries) w = std::max(w, e->description.type.size());
  for (const auto* e : entries) {
    os << e->description.type << std::string(w + 2 - e->description.type.size(), ' ')
       << e->description.doc << "\n";
  }
  return os.str();
}

std::string describe_text(const BlockDescription& d) {
  std::ostringstream os;
  os << d.type << " — " << d.doc << "\n";
  const auto ports = [&](const char* title, const std::vector<PortSpec>& list, bool inputs) {
    os << "\n" << title << ":\n";
    if (list.empty()) os << "  (none)\n";
    for (const auto& p : list) {
      os << "  " << p.name << "  [" << (p.unit.empty() ? "-" : p.unit) << "]  width "
         << width_text(p);
      if (inputs) os << (p.feedthrough ? ", direct feedthrough" : ", no feedthrough");
      const std::string extra = inputs ? optional_text(p) : reads_text(p);
      if (!extra.empty()) os << ", " << extra;
      os << "\n      " << p.doc << "\n";
    }
  };
  ports("inputs", d.inputs, true);
  ports("outputs", d.outputs, false);
  os << "\nparameters:\n";
  if (d.params.empty()) os << "  (none)\n";
  for (const auto& p : d.params) {
    os << "  " << p.name << "  (" << kind_name(p.kind) << ", "
       << (p.unit.empty() ? "no unit" : p.unit) << ")  default: " << p.default_text();
    const std::string range = p.range_text();
    if (!range.empty()) os << "  range: " << range;
    os << "\n      " << p.doc << "\n";
  }
  return os.str();
}

std::string solver_keys_text() {
  std::ostringstream os;
  os << "[solver] keys:\n";
  for (const auto& k : solver_key_docs()) {
    os << "  " << k.key << "  (" << k.kind << ")  default: " << k.default_text << "\n      "
       << k.doc << "\n";
  }
  return os.str();
}

std::string blocks_markdown() {
  std::ostringstream os;
  os << "# Block reference\n\n"
     << "Generated from the block registry by `piezosim docs`; do not edit by hand (a test "
        "fails when this file is stale). `piezosim describe TYPE` prints the same for one "
        "type.\n\n";
  const auto entries = BlockRegistry::instance().sorted();
  os << "| type | what it is |\n|---|---|\n";
  for (const auto* e : entries) {
    os << "| [`" << e->description.type << "`](#"
       << e->description.type.substr(0, e->description.type.find('.'))
       << e->description.type.substr(e->description.type.find('.') + 1) << ") | "
       << md_escape(e->description.doc) << " |\n";
  }
  for (const auto* e : entries) {
    const BlockDescription& d = e->description;
    os << "\n## " << d.type << "\n\n" << d.doc << "\n\n";
    const auto ports = [&](const char* title, const std::vector<PortSpec>& list, bool inputs) {
      os << "**" << title << "**";
      if (list.empty()) {
        os << ": none\n\n";
        return;
      }
      os << "\n\n| port | unit | width |" << (inputs ? " feedthrough |" : "") << " description |\n"
         << "|---|---|---|" << (inputs ? "---|" : "") << "---|\n";
      for (const auto& p : list) {
        os << "| `" << p.name << "` | " << (p.unit.empty() ? "–" : p.unit) << " | " << width_text(p)
           << " | ";
        if (inputs) os << (p.feedthrough ? "yes" : "no") << " | ";
        const std::string extra = inputs ? optional_text(p) : reads_text(p);
        if (!extra.empty()) os << "*" << extra << ".* ";
        os << md_escape(p.doc) << " |\n";
      }
      os << "\n";
    };
    ports("Inputs", d.inputs, true);
    ports("Outputs", d.outputs, false);
    os << "**Parameters**";
    if (d.params.empty()) {
      os << ": none\n";
      continue;
    }
    os << "\n\n| name | kind | unit | default | range | description |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& p : d.params) {
      os << "| `" << p.name << "` | " << kind_name(p.kind) << " | "
         << (p.unit.empty() ? "–" : p.unit) << " | `" << md_escape(p.default_text()) << "` | "
         << md_escape(p.range_text()) << " | " << md_escape(p.doc) << " |\n";
    }
  }
  return os.str();
}

}  // namespace piezosim
