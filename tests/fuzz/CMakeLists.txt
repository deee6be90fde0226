# libFuzzer targets (tests/fuzz/README.md). Two roles:
#   * GREENWAVE_FUZZ=ON (a clang build of its own, configured by the block below or by hand):
#     the fuzz_* executables, everything instrumented with ASan + UBSan + coverage;
#   * the normal (GCC) build with tests: builds that clang tree as an external project in
#     <build>/fuzz and runs each target for a short fixed budget on its committed corpus.
set(GW_FUZZ_TARGETS frame_decoder e2e_receiver isotp_receiver traj_table candump_line scenario_toml bus_uri slcan_parser)

if(GREENWAVE_FUZZ)
  set(_deps_frame_decoder gw_can_codec)
  set(_deps_e2e_receiver gw_e2e)
  set(_deps_isotp_receiver gw_isotp gw_traj_cache)
  set(_deps_traj_table gw_traj_cache)
  set(_deps_candump_line gw_trace)
  set(_deps_scenario_toml gw_scenario)
  set(_deps_bus_uri gw_bus_uri)
  set(_deps_slcan_parser gw_hal_slcan)
  add_custom_target(gw_fuzz_targets)
  foreach(t ${GW_FUZZ_TARGETS})
    gw_executable(fuzz_${t} SOURCES fuzz_${t}.cpp DEPS ${_deps_${t}})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(gw_fuzz_targets fuzz_${t})
  endforeach()
  # Seed writer for the binary corpora: a plain program (no libFuzzer main).
  gw_executable(fuzz_make_seeds SOURCES make_seeds.cpp DEPS gw_dbc gw_e2e gw_traj_cache)
  add_dependencies(gw_fuzz_targets fuzz_make_seeds)
  return()
endif()

option(GREENWAVE_FUZZ_TESTS "Build the libFuzzer targets with clang and run each briefly in CTest" ON)
if(NOT GREENWAVE_FUZZ_TESTS)
  return()
endif()
find_program(GW_CLANGXX NAMES clang++ clang++-14)
if(NOT GW_CLANGXX)
  message(FATAL_ERROR "tests/fuzz needs clang++ with libFuzzer (run tools/bootstrap, or -DGREENWAVE_FUZZ_TESTS=OFF)")
endif()
include(ExternalProject)
set(GW_FUZZ_BINARY_DIR ${PROJECT_BINARY_DIR}/fuzz)
ExternalProject_Add(gw_fuzz_build
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${GW_FUZZ_BINARY_DIR}
  CMAKE_GENERATOR Ninja
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${GW_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGREENWAVE_FUZZ=ON
             -DGREENWAVE_BUILD_TESTS=OFF -DGREENWAVE_BUILD_BENCH=OFF -DGREENWAVE_SANITIZE=OFF
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${GW_FUZZ_BINARY_DIR} --target gw_fuzz_targets
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  USES_TERMINAL_BUILD ON)

# Each target: the committed corpus (read only, regression inputs included) plus a scratch
# corpus in the build tree, GW_FUZZ_CI_SECONDS of fuzzing; any crash, leak, timeout or
# broken invariant fails the test and leaves its input in <build>/fuzz-artifacts/.
set(GW_FUZZ_CI_SECONDS 12 CACHE STRING "Seconds each fuzz target runs in CTest")
foreach(t ${GW_FUZZ_TARGETS})
  set(_extra)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
    set(_extra -dict=${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
  endif()
  add_test(NAME fuzz.${t}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
            ${GW_FUZZ_BINARY_DIR}/tests/fuzz/fuzz_${t} -max_total_time=${GW_FUZZ_CI_SECONDS} -timeout=10
            -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${PROJECT_BINARY_DIR}/fuzz-artifacts/${t}-
            ${_extra} ${PROJECT_BINARY_DIR}/fuzz-scratch/${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz-scratch/${t} ${PROJECT_BINARY_DIR}/fuzz-artifacts)
endforeach()
