# A plugin that claims to be built against another piezosim release (tests/framework/cli/plugin_test.cpp).
cmake_minimum_required(VERSION 3.25)
project(bad_version LANGUAGES CXX)
find_package(piezosim REQUIRED)
piezosim_add_plugin(bad_version bad_version.cpp)
