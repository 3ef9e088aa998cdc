# libFuzzer targets (PZ_FUZZ=ON, the `fuzz` preset: clang-14, the whole build instrumented with
# -fsanitize=fuzzer-no-link,address,undefined). tests/fuzz/README.md says how to run them; ctest
# runs each for a short while (PZ_FUZZ_SECONDS, 20 s) from its seed corpus and its regressions.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PZ_FUZZ=ON needs clang (libFuzzer): use the `fuzz` preset (clang++-14)")
endif()
set(PZ_FUZZ_SECONDS 20 CACHE STRING "How long ctest runs each fuzz target (s)")

# The longest input: the scenarios of scenarios/ (seeds) reach 16 kB, tables and overrides are
# short.
set(PZ_FUZZ_MAX_LEN_scenario 16384)
set(PZ_FUZZ_MAX_LEN_from_file 4096)
set(PZ_FUZZ_MAX_LEN_overrides 4096)

# from_file's short run goes on past a crash (libFuzzer's fork mode, -ignore_crashes=1): a
# corrupt local heap crashes HDF5 1.10.8 itself inside H5Lexists (docs/reliability.md, bug 8),
# and mutations of the seeds reach it within seconds. piezosim reads a user's HDF5 file in its
# reading process, where that crash is an Error; the fuzzers read in-process, for coverage
# (tests/fuzz/README.md, "Upstream crashes"). Its artifacts are still written; the regression
# and upstream inputs run in the suite (fuzz_regressions_test) either way.
set(PZ_FUZZ_EXTRA_from_file -fork=1 -ignore_crashes=1)

foreach(target scenario from_file overrides)
  set(exe ${target}_fuzzer)
  add_executable(${exe} ${exe}.cpp)
  target_link_libraries(${exe} PRIVATE piezosim_core ${PZ_PRIVATE_DEPS})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${HDF5_INCLUDE_DIRS})
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  # New inputs go to the build tree's corpus; the seeds and regressions are only read.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  add_test(NAME fuzz:${target}
    COMMAND ${exe} ${PZ_FUZZ_EXTRA_${target}} -max_total_time=${PZ_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -max_len=${PZ_FUZZ_MAX_LEN_${target}} -print_final_stats=1 -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}-
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
            ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set_tests_properties(fuzz:${target} PROPERTIES LABELS fuzz
                       TIMEOUT 300)
endforeach()
