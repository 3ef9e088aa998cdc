// A plugin's entry point (framework/plugin_abi.hpp): piezosim_add_plugin() adds this file to
// every plugin, so that the loader can tell a piezosim plugin of this ABI from any other library.
#include "framework/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const int piezosim_plugin_abi_version =
    PIEZOSIM_PLUGIN_ABI_VERSION;
