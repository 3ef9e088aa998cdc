// `piezosim modal FILE.toml [-o OUT.h5] [--set K=V …] [--points N]`: the natural frequencies and
// mode shapes of every structural block (plant.rod, plant.stepped_beam) of a scenario.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/diagram.hpp"
#include "framework/error.hpp"
#include "framework/modal/modal_structure.hpp"
#include "framework/scenario.hpp"
#include "output/modes_file.hpp"

namespace piezosim::cli {

int command_modal(const std::vector<std::string>& args) {
  const auto app = make_command(
      "modal",
      "Prints the undamped natural frequencies (Hz) of every plant.rod and plant.stepped_beam of\n"
      "the scenario. With -o, writes /modes/<block>/frequencies (Hz), /modes/<block>/x (m, a\n"
      "dimension scale) and /modes/<block>/shapes (mode x x, mass-normalised).");
  std::string file;
  std::string output;
  std::vector<std::string> overrides;
  int points = 101;
  app->add_option("FILE", file, "the scenario (.toml)")->required();
  app->add_option("-o,--output", output, "write the modes to this HDF5 file")->type_name("OUT.h5");
  app->add_option("--points", points, "points along the structure for the mode shapes")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  add_set_option(*app, overrides);
  if (const auto status = parse_command_line(*app, args)) return *status;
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
