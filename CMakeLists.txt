cmake_minimum_required(VERSION 3.25)
project(piezosim VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(doctest REQUIRED)
# MPI is optional: with it, `piezosim sweep` shares runs between ranks.
find_package(MPI COMPONENTS C)

add_compile_options(-Wall -Wextra -Wpedantic)

# ccache where it is installed (.ci/install-deps installs it): a fresh clone recompiles only what
# changed since this machine last built it. CCACHE_BASEDIR takes the clone's own path out of the
# hash; CCACHE_NOHASHDIR keeps the build folder out of it too, which -g (the asan preset) would
# otherwise put there. PZ_CCACHE=OFF, or a launcher of one's own, turns it off.
option(PZ_CCACHE "Compile through ccache when it is installed" ON)
find_program(PZ_CCACHE_PROGRAM ccache)
if(PZ_CCACHE AND PZ_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${PZ_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

# Usage requirements of the public headers: what a block (built in or a plugin) needs.
add_library(piezosim_headers INTERFACE)
target_include_directories(piezosim_headers INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/piezosim>)
target_compile_definitions(piezosim_headers INTERFACE PIEZOSIM_VERSION="${PROJECT_VERSION}")
target_compile_features(piezosim_headers INTERFACE cxx_std_20)
target_link_libraries(piezosim_headers INTERFACE Eigen3::Eigen)

# muparser (Debian's libmuparser-dev) parses math.expression's formulas.
# NLopt (Debian's libnlopt-cxx-dev, 2.7) is the one optimiser: framework/tune/optimizer.hpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt>=2.7)

find_path(MUPARSER_INCLUDE_DIR muParser.h REQUIRED)
find_library(MUPARSER_LIBRARY muparser REQUIRED)

set(PZ_PRIVATE_DEPS
  SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixdense_shared Boost::graph tomlplusplus::tomlplusplus ${MUPARSER_LIBRARY}
  PkgConfig::NLOPT
  ${CMAKE_DL_LIBS})
# HDF5 is linked into the executables, not into libpiezosim.so (cmake/piezosim_hdf5.cmake).
include(cmake/piezosim_hdf5.cmake)

# Blocks: objects linked into the library whole, so that every PZ_REGISTER_BLOCK survives.
file(GLOB_RECURSE PZ_BLOCK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/blocks/*.cpp)
add_library(piezosim_blocks OBJECT ${PZ_BLOCK_SOURCES})
target_link_libraries(piezosim_blocks PUBLIC piezosim_headers PRIVATE ${PZ_PRIVATE_DEPS})
target_include_directories(piezosim_blocks PRIVATE ${HDF5_INCLUDE_DIRS} ${MUPARSER_INCLUDE_DIR})
set_target_properties(piezosim_blocks PROPERTIES POSITION_INDEPENDENT_CODE ON)

# libpiezosim.so: framework (block API, registry, loader, graph, engine), solvers, output and
# the built-in blocks. Shared, so that plugins loaded at run time register their blocks in the
# same registry.
file(GLOB PZ_CORE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/framework/*.cpp
     ${PROJECT_SOURCE_DIR}/framework/sweep/*.cpp
     ${PROJECT_SOURCE_DIR}/framework/engine/*.cpp
     ${PROJECT_SOURCE_DIR}/framework/modal/*.cpp
     ${PROJECT_SOURCE_DIR}/framework/tune/*.cpp
     ${PROJECT_SOURCE_DIR}/framework/identify/*.cpp
     ${PROJECT_SOURCE_DIR}/solvers/*.cpp
     ${PROJECT_SOURCE_DIR}/output/*.cpp)
# What piezosim-hdf5-reader runs (below) is compiled once, into the library and into the helper,
# which needs nothing else of the library: without libpiezosim.so's dependencies it starts in a
# third of the time.
set(PZ_HDF5_READ_SOURCES
    ${PROJECT_SOURCE_DIR}/framework/error.cpp
    ${PROJECT_SOURCE_DIR}/output/hdf5_support.cpp
    ${PROJECT_SOURCE_DIR}/output/hdf5_direct_access.cpp
    ${PROJECT_SOURCE_DIR}/output/hdf5_helper_access.cpp)
list(REMOVE_ITEM PZ_CORE_SOURCES ${PZ_HDF5_READ_SOURCES})
add_library(piezosim_hdf5_read OBJECT ${PZ_HDF5_READ_SOURCES})
target_link_libraries(piezosim_hdf5_read PUBLIC piezosim_headers)
target_include_directories(piezosim_hdf5_read PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_options(piezosim_hdf5_read PRIVATE -fno-semantic-interposition)
set_target_properties(piezosim_hdf5_read PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(piezosim_core SHARED ${PZ_CORE_SOURCES} $<TARGET_OBJECTS:piezosim_blocks>
                                 $<TARGET_OBJECTS:piezosim_hdf5_read>)
target_link_libraries(piezosim_core PUBLIC piezosim_headers PRIVATE ${PZ_PRIVATE_DEPS})
target_include_directories(piezosim_core PRIVATE ${HDF5_INCLUDE_DIRS})
# Every executable that links the library supplies its HDF5 (see cmake/piezosim_hdf5.cmake).
target_link_libraries(piezosim_core INTERFACE
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:${PZ_HDF5_LINK}>")
# Calls inside the library need not go through the PLT.
target_compile_options(piezosim_core PRIVATE -fno-semantic-interposition)
target_compile_options(piezosim_blocks PRIVATE -fno-semantic-interposition)
# The same for the dynamic loader: the library's calls of its own functions (vtables, the
# registry's factories) are bound when it is linked, not looked up by name at every start.
target_link_options(piezosim_core PRIVATE -Wl,-Bsymbolic-functions)
set_target_properties(piezosim_core PROPERTIES OUTPUT_NAME piezosim EXPORT_NAME piezosim
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# piezosim-hdf5-reader: the child process in which a Hdf5Reader reads a user's HDF5 file
# (output/hdf5_file_access.hpp). The library looks for it beside itself (the build tree) or in
# its piezosim/ folder (an installation).
add_executable(piezosim_hdf5_reader ${PROJECT_SOURCE_DIR}/output/helper/piezosim_hdf5_reader.cpp
               $<TARGET_OBJECTS:piezosim_hdf5_read>)
target_link_libraries(piezosim_hdf5_reader PRIVATE piezosim_headers ${PZ_HDF5_LINK} ${CMAKE_DL_LIBS})
set_target_properties(piezosim_hdf5_reader PROPERTIES OUTPUT_NAME piezosim-hdf5-reader
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The CLI.
file(GLOB PZ_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/framework/cli/*.cpp)
add_executable(piezosim ${PZ_CLI_SOURCES})
target_link_libraries(piezosim PRIVATE piezosim_core ${PZ_PRIVATE_DEPS})
target_include_directories(piezosim PRIVATE ${HDF5_INCLUDE_DIRS})
set_target_properties(piezosim PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_definitions(piezosim PRIVATE PZ_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
add_dependencies(piezosim piezosim_hdf5_reader)
# MPI: a module the CLI loads only under an MPI launcher (framework/cli/mpi/mpi_module.hpp), so
# an ordinary start does not load OpenMPI. It lands beside the executable in the build tree.
if(MPI_C_FOUND)
  add_library(piezosim_mpi MODULE ${PROJECT_SOURCE_DIR}/framework/cli/mpi/mpi_comm.cpp)
  target_link_libraries(piezosim_mpi PRIVATE piezosim_headers MPI::MPI_C)
  set_target_properties(piezosim_mpi PROPERTIES OUTPUT_NAME piezosim-mpi PREFIX "lib"
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_compile_definitions(piezosim PRIVATE PZ_HAVE_MPI=1)
  target_link_libraries(piezosim PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(piezosim piezosim_mpi)
  install(TARGETS piezosim_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/piezosim)
endif()

# Installation: the CLI, the library, the headers and a CMake package for plugins
# (find_package(piezosim) → piezosim::piezosim and piezosim_add_plugin()).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS piezosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS piezosim_hdf5_reader RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/piezosim)
install(TARGETS piezosim_core piezosim_headers EXPORT piezosimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY framework solvers output blocks DESTINATION include/piezosim
        FILES_MATCHING PATTERN "*.hpp" PATTERN "python" EXCLUDE PATTERN "cli" EXCLUDE)
# The Python post-processing package (output/python/piezosim), for Debian's python3.
install(DIRECTORY output/python/piezosim DESTINATION lib/python3/dist-packages
        PATTERN "__pycache__" EXCLUDE)
install(EXPORT piezosimTargets NAMESPACE piezosim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/piezosim)
configure_package_config_file(cmake/piezosimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/piezosimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/piezosim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/piezosimConfigVersion.cmake
  COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/piezosimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/piezosimConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/piezosim_plugin_entry.cpp
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/piezosim)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
# PZ_FUZZ=ON (the `asan` and `fuzz` presets, clang-14 with -fsanitize=fuzzer-no-link): the
# libFuzzer targets of tests/fuzz/ and their short runs (ctest label "fuzz").
option(PZ_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(PZ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
