cmake_minimum_required(VERSION 3.25)
project(piezosim VERSION 0.1.0 LANGUAGES C CXX)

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

# Core: framework (block API, registry, loader, graph, engine), solvers, output.
file(GLOB PZ_CORE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/framework/*.cpp
     ${PROJECT_SOURCE_DIR}/solvers/*.cpp
     ${PROJECT_SOURCE_DIR}/output/*.cpp)
add_library(piezosim_core STATIC ${PZ_CORE_SOURCES})
target_include_directories(piezosim_core PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(piezosim_core PUBLIC PIEZOSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(piezosim_core PUBLIC
  Eigen3::Eigen SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixdense_shared Boost::graph tomlplusplus::tomlplusplus
  ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES})
set_target_properties(piezosim_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Blocks: an OBJECT library, so that every PZ_REGISTER_BLOCK survives linking.
file(GLOB_RECURSE PZ_BLOCK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/blocks/*.cpp)
add_library(piezosim_blocks OBJECT ${PZ_BLOCK_SOURCES})
target_link_libraries(piezosim_blocks PUBLIC piezosim_core)

# The CLI.
file(GLOB PZ_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/framework/cli/*.cpp)
add_executable(piezosim ${PZ_CLI_SOURCES} $<TARGET_OBJECTS:piezosim_blocks>)
target_link_libraries(piezosim PRIVATE piezosim_core)
if(MPI_C_FOUND)
  target_link_libraries(piezosim PRIVATE MPI::MPI_C)
  target_compile_definitions(piezosim PRIVATE PZ_HAVE_MPI=1)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
