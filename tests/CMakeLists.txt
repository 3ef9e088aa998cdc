# One doctest binary holding every unit; ctest sees each TEST_CASE separately.
# tests/ mirrors the source tree: tests/framework/engine/ tests framework/engine*, and so on.
file(GLOB_RECURSE PZ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER PZ_TEST_SOURCES EXCLUDE REGEX "/tests/(benchmarks|data|fuzz)/|/tests/main\\.cpp$")
add_executable(piezosim_tests main.cpp ${PZ_TEST_SOURCES})
target_link_libraries(piezosim_tests PRIVATE piezosim_core doctest::doctest ${PZ_PRIVATE_DEPS})
target_include_directories(piezosim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
# The tests and benchmarks read these paths at run time (tests/support/build_paths.hpp), so
# that no object's command line holds the clone's path and ccache hits in a fresh clone.
set(PZ_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/build_paths.txt CONTENT
  "source_dir=${PROJECT_SOURCE_DIR}\nbinary_dir=${PROJECT_BINARY_DIR}\ncli=$<TARGET_FILE:piezosim>\nplugin_dir=${PZ_TEST_PLUGIN_DIR}\n")
add_dependencies(piezosim_tests piezosim)
# The CLI's pure helpers that have unit tests of their own (the rest is tested by running it).
target_sources(piezosim_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/cli/progress_bar.cpp)

# doctest_discover_tests hands each name to CTest as a list element: a ';' in a TEST_CASE name
# splits it into tests whose --test-case filter selects nothing, and which therefore pass without
# running. Such a name is refused here, at configure time.
foreach(src ${PZ_TEST_SOURCES})
  file(STRINGS ${src} pz_bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(pz_bad_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';', which CTest would split into "
                        "tests that run nothing; write ',' instead")
  endif()
endforeach()

include(doctest)
# A case whose tool is missing exits with 77, reported as Skipped, never as passed
# (tests/support/skip.hpp).
doctest_discover_tests(piezosim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT PZ_SKIP_RETURN_CODE=77)

# Benchmarks are programs, not tests.
file(GLOB PZ_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*.cpp)
# bench_w2.cpp and bench_afm.cpp are workloads of piezosim-bench, not programs of their own.
list(REMOVE_ITEM PZ_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_w2.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_afm.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_tune.cpp)
foreach(src ${PZ_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE piezosim_core ${PZ_PRIVATE_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
  add_dependencies(${name} piezosim)
endforeach()
target_sources(piezosim-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_w2.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_afm.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_tune.cpp)

# Python post-processing tests (output/python): each tests/output/python/test_*.py is one ctest test,
# run with Debian's python3 (which has h5py and numpy), against the built CLI.
file(GLOB PZ_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/output/python/test_*.py)
foreach(py ${PZ_PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME python:${name} COMMAND /usr/bin/python3 ${py})
  set_tests_properties(python:${name} PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/output/python;PIEZOSIM=$<TARGET_FILE:piezosim>;PZ_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  # unittest ends "OK (skipped=N)" when every test passed but some skipped (a missing module).
  set_tests_properties(python:${name} PROPERTIES SKIP_REGULAR_EXPRESSION "OK \\(skipped=")
endforeach()

# Lint, inside the README's test command (so .ci/run checks it): formatting (.clang-format) and
# clang-tidy (.clang-tidy, over compile_commands.json, 2 jobs) of the project's own sources.
add_test(NAME lint:clang-format
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME lint:clang-tidy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_tidy.py ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR} 2)
set_tests_properties(lint:clang-tidy PROPERTIES PROCESSORS 2 TIMEOUT 1800)
# The `asan` test preset excludes label "lint": the lint tests run clang tools over the sources
# and execute nothing piezosim built, so a sanitizer has nothing to check in them.
set_tests_properties(lint:clang-format lint:clang-tidy PROPERTIES LABELS lint)

# Test plugins (tests/data/plugins/faults/, tests/framework/cli/plugin_faults_test.cpp): the
# loader's refusals and a plugin block's faults at run time. Built here beside the tests rather
# than out of tree against an installation, which plugin_test.cpp already covers.
set(PZ_PLUGIN_ENTRY ${PROJECT_SOURCE_DIR}/cmake/piezosim_plugin_entry.cpp)
function(pz_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE piezosim_headers)
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${PZ_TEST_PLUGIN_DIR})
  add_dependencies(piezosim_tests ${name})
endfunction()
set(PZ_FAULT_PLUGINS ${CMAKE_CURRENT_SOURCE_DIR}/data/plugins/faults)
pz_test_plugin(pz_faulty_blocks ${PZ_FAULT_PLUGINS}/faulty_blocks.cpp ${PZ_PLUGIN_ENTRY})
pz_test_plugin(pz_no_entry ${PZ_FAULT_PLUGINS}/no_entry.cpp)
pz_test_plugin(pz_other_abi ${PZ_FAULT_PLUGINS}/other_abi.cpp)
pz_test_plugin(pz_registration_throws ${PZ_FAULT_PLUGINS}/registration_throws.cpp ${PZ_PLUGIN_ENTRY})
pz_test_plugin(pz_registration_terminates ${PZ_FAULT_PLUGINS}/registration_terminates.cpp
               ${PZ_PLUGIN_ENTRY})
pz_test_plugin(pz_twin_a ${PZ_FAULT_PLUGINS}/twin.cpp ${PZ_PLUGIN_ENTRY})
pz_test_plugin(pz_twin_b ${PZ_FAULT_PLUGINS}/twin.cpp ${PZ_PLUGIN_ENTRY})
