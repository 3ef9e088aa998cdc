// Plugins: shared libraries of blocks loaded at run time.
//
// A plugin is built against the installed package (find_package(piezosim),
// piezosim_add_plugin(name sources…)) and registers its blocks with PZ_REGISTER_BLOCK like
// built-in ones. A scenario names it with a top-level `plugins = ["path/libmyblocks.so"]`
// (relative paths are relative to the scenario's folder). Loading runs the plugin's
// registrations; a plugin is refused, with an error naming it, when it is not a shared library,
// has no piezosim entry point or another plugin ABI (framework/plugin_abi.hpp), was built
// against another version, registers no block, a registration throws or a type name is taken.
//
// Trust (docs/custom-blocks.md): a plugin is native code that runs with the user's rights as
// soon as it is loaded; nothing here sandboxes it. `--no-plugins` refuses every plugin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/error.hpp"

namespace piezosim {

/// Loads a plugin once (later calls with the same canonical path do nothing).
/// @throws ScenarioError at `where` when it cannot be loaded, is refused (see above) or plugins
/// are not allowed (set_plugins_allowed(false)).
void load_plugin(const std::string& path, const SourceLocation& where);

/// `--no-plugins`: with false, every later load_plugin() is refused (a user error).
void set_plugins_allowed(bool allowed);

/// The canonical paths of the plugins loaded so far, in load order.
std::vector<std::string> loaded_plugins();

/// While load_plugin() runs a plugin's static initialisers (its dlopen()): the error that the
/// exception being handled (std::current_exception) is, a block registration that threw,
/// naming the plugin: what load_plugin() throws when the exception reaches it. std::nullopt at
/// any other time. Also for the command line's terminate handler (framework/cli/main.cpp): the
/// C++ standard lets an exception out of a static initialiser end in std::terminate (g++ and
/// glibc unwind it out of dlopen() instead, where load_plugin() catches it).
std::optional<ScenarioError> plugin_registration_error();

}  // namespace piezosim
