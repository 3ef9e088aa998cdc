// Plugins: shared libraries of blocks loaded at run time.
//
// A plugin is built against the installed package (find_package(piezosim),
// piezosim_add_plugin(name sources…)) and registers its blocks with PZ_REGISTER_BLOCK like
// built-in ones. A scenario names it with a top-level `plugins = ["path/libmyblocks.so"]`
// (relative paths are relative to the scenario's folder). Loading runs the plugin's
// registrations; the registry checks that each was compiled against this version of piezosim.
#pragma once

#include <string>

#include "framework/error.hpp"

namespace piezosim {

/// Loads a plugin once (later calls with the same canonical path do nothing).
/// @throws ScenarioError at `where` when it cannot be loaded, registers nothing, or was built
/// against another version.
void load_plugin(const std::string& path, const SourceLocation& where);

}  // namespace piezosim
