// The binary interface between piezosim and its plugins (framework/plugin.hpp).
//
// Every plugin exports the C symbol `piezosim_plugin_abi_version` (an int), its entry point:
// piezosim_add_plugin() compiles cmake/piezosim_plugin_entry.cpp into it, which defines the
// symbol from this header. load_plugin() refuses a library without the symbol (it is not a
// piezosim plugin) and one whose value differs from this build's (it was compiled against block
// and registry headers of another layout). Raise the number whenever a change to Block,
// BlockArgs, BlockDescription or BlockRegistry's inline code changes what a plugin compiles to.
#pragma once

/// The plugin ABI of these headers.
#define PIEZOSIM_PLUGIN_ABI_VERSION 1
/// The name of the entry-point symbol, for dlsym().
#define PIEZOSIM_PLUGIN_ENTRY_SYMBOL "piezosim_plugin_abi_version"
