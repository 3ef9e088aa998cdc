// Internal to framework/plugin.cpp and framework/registry.cpp: while a plugin loads
// (BlockRegistry::begin_plugin() to end_plugin()), its registrations are held back; the loader
// checks the library (entry point, ABI, version, names) and then keeps or drops them all, so
// that a refused plugin adds no block type. Kept out of registry.hpp, whose layout every block
// and plugin compiles against (framework/plugin_abi.hpp).
#pragma once

namespace piezosim::internal {

/// Adds the held-back registrations of the plugin just loaded to the registry, remembering that
/// plugin as their origin (for the message about a type name registered twice).
void commit_plugin_registrations();
/// Drops them.
void discard_plugin_registrations();

}  // namespace piezosim::internal
