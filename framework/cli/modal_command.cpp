// `piezosim modal FILE.toml [-o OUT.h5] [--set K=V …] [--points N]`: the natural frequencies and
// mode shapes of every structural block (plant.rod, plant.stepped_beam) of a scenario.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/diagram.hpp"
#include "framework/error.hpp"
#include "framework/modal/modal_structure.hpp"
#include "framework/scenario.hpp"
#include "output/modes_file.hpp"

namespace piezosim::cli {

namespace {
const char* kModalUsage =
    "usage: piezosim modal FILE.toml [-o OUT.h5] [--points N] [--set KEY=VALUE ...]\n"
    "\n"
    "Prints the undamped natural frequencies (Hz) of every plant.rod and plant.stepped_beam of\n"
    "the scenario. With -o, writes /modes/<block>/frequencies (Hz), /modes/<block>/x (m, a\n"
    "dimension scale) and /modes/<block>/shapes (mode × x, mass-normalised), with N points\n"
    "along the structure (default 101).\n";

int modal_usage_error(const std::string& what) {
  std::cerr << "piezosim modal: error: " << what << "\n" << kModalUsage;
  return kExitUser;
}
}  // namespace

int command_modal(const std::vector<std::string>& args) {
  std::string file;
  std::string output;
  std::vector<std::string> overrides;
  int points = 101;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kModalUsage;
      return kExitOk;
    }
    const bool takes_value = a == "-o" || a == "--set" || a == "--points";
    if (takes_value && i + 1 >= args.size()) return modal_usage_error(a + " needs a value");
    if (a == "-o") {
      output = args[++i];
    } else if (a == "--set") {
      overrides.push_back(args[++i]);
    } else if (a == "--points") {
      try {
        points = std::stoi(args[++i]);
      } catch (const std::exception&) {
        points = 0;
      }
      if (points < 2) return modal_usage_error("--points needs an integer ≥ 2");
    } else if (!a.empty() && a[0] == '-') {
      return modal_usage_error("unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return modal_usage_error("unexpected argument '" + a + "'");
    }
  }
  if (file.empty()) return modal_usage_error("modal needs a scenario FILE");
  try {
    const Scenario sc = load_scenario(file, overrides);
    const auto diagram = Diagram::build(sc);
    std::vector<ModesRecord> records;
    for (const auto& node : diagram->nodes()) {
      const auto* s = dynamic_cast<const modal::ModalStructure*>(node.block.get());
      if (s == nullptr) continue;
      const modal::ModeTable t = s->mode_table(points);
      std::printf("%s (%s): %d modes\n", node.block->name().c_str(), node.block->type().c_str(),
                  static_cast<int>(t.frequencies.size()));
      for (Eigen::Index r = 0; r < t.frequencies.size(); ++r) {
        std::printf("  mode %-3ld f = %.6g Hz\n", static_cast<long>(r + 1), t.frequencies(r));
      }
      ModesRecord rec{node.block->name(),
                      {t.frequencies.data(), t.frequencies.data() + t.frequencies.size()},
                      {t.x.data(), t.x.data() + t.x.size()},
                      {}};
      rec.shapes.reserve(static_cast<std::size_t>(t.shapes.size()));
      for (Eigen::Index r = 0; r < t.shapes.rows(); ++r) {
        for (Eigen::Index j = 0; j < t.shapes.cols(); ++j) rec.shapes.push_back(t.shapes(r, j));
      }
      records.push_back(std::move(rec));
    }
    if (records.empty()) {
      std::cerr << "piezosim modal: error: " << file
                << " has no plant.rod or plant.stepped_beam block\n";
      return kExitUser;
    }
    if (!output.empty()) {
      try {
        write_modes_file(output, records);
      } catch (const Error& e) {
        std::cerr << "piezosim modal: error: cannot write '" << output << "': " << e.what()
                  << "\n  hint: check that the folder exists and is writable\n";
        return kExitUser;
      }
      std::printf("output: %s\n", output.c_str());
    }
    return kExitOk;
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
}

}  // namespace piezosim::cli
