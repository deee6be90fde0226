# Target conventions for greenwave. Every target goes through one of these helpers so the
# warning and language rules are stated once.

set(GW_COMMON_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor)
# Firmware: the rules of a fixed-memory ECU image (docs/spec.md §3.1).
set(GW_FIRMWARE_FLAGS -fno-exceptions -fno-rtti -Wconversion -Wold-style-cast -Wdouble-promotion
    -fno-threadsafe-statics)

if(GREENWAVE_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex, std::function)
  # when ASan instrumentation meets -O1 (GCC PR 105593 family); the release build keeps the
  # warning as an error.
  list(APPEND GW_COMMON_WARNINGS -Wno-maybe-uninitialized)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GREENWAVE_FUZZ)
  # The libFuzzer build (tests/fuzz): clang, every library instrumented for coverage and
  # checked by ASan + UBSan; the fuzz executables add -fsanitize=fuzzer (libFuzzer's main).
  # Warnings stay on but are not errors here: clang's set differs from GCC's, and the GCC
  # builds (dev, release) are the ones that hold the code to -Werror.
  list(REMOVE_ITEM GW_COMMON_WARNINGS -Werror)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Repository root is the include root: #include "firmware/model/energy_model.hpp". Firmware
# targets get a narrower root instead: GW_FIRMWARE_INCLUDE_ROOT holds only firmware/, hal/ and
# can_dbc/ (links into the source tree), so firmware cannot include sim_host/, tools/ or tests/
# (tests/layering proves it).
set(GW_FIRMWARE_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/firmware_include)
file(MAKE_DIRECTORY ${GW_FIRMWARE_INCLUDE_ROOT})
foreach(_gw_layer firmware hal can_dbc)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_gw_layer} ${GW_FIRMWARE_INCLUDE_ROOT}/${_gw_layer} SYMBOLIC)
endforeach()

# The platform's DP slicing as a generated header (firmware/scheduler/task_table.hpp), so that
# a change rebuilds only what includes it.
function(gw_generate_platform_config)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/templates/dp_slicing.hpp.in
                 ${PROJECT_BINARY_DIR}/generated/firmware_config/dp_slicing.hpp @ONLY)
endfunction()

function(_gw_common target)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_compile_options(${target} PRIVATE ${GW_COMMON_WARNINGS})
endfunction()

# gw_firmware_library(name SOURCES ... [DEPS ...])
function(gw_firmware_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  if(A_SOURCES)
    add_library(${name} STATIC ${A_SOURCES})
    target_include_directories(${name} PUBLIC ${GW_FIRMWARE_INCLUDE_ROOT} ${PROJECT_BINARY_DIR}/generated)
    target_compile_options(${name} PRIVATE ${GW_COMMON_WARNINGS} ${GW_FIRMWARE_FLAGS})
    target_link_libraries(${name} PUBLIC ${A_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${GW_FIRMWARE_INCLUDE_ROOT} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(${name} INTERFACE ${A_DEPS})
  endif()
endfunction()

# gw_host_library(name SOURCES ... [DEPS ...])
function(gw_host_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  _gw_common(${name})
  target_link_libraries(${name} PUBLIC ${A_DEPS})
endfunction()

# gw_executable(name SOURCES ... [DEPS ...])
function(gw_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  _gw_common(${name})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
endfunction()

# gw_test(name SOURCES ... [DEPS ...]): a GoogleTest binary, each TEST discovered by CTest.
function(gw_test name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  _gw_common(${name})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
               ENVIRONMENT_MODIFICATION "GREENWAVE_BINARY_DIR=set:${PROJECT_BINARY_DIR}")
endfunction()

# gw_benchmark(name SOURCES ... [DEPS ...]): a Google Benchmark binary (not a CTest test:
# figures are printed, never asserted against the wall clock).
function(gw_benchmark name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT GREENWAVE_BUILD_BENCH)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  _gw_common(${name})
  target_link_libraries(${name} PRIVATE ${A_DEPS} benchmark::benchmark)
endfunction()

# Adds every immediate subdirectory of the current one that has a CMakeLists.txt, so each
# module (and each module's tests) is owned by one file and parents need no edits.
macro(gw_add_subdirectories)
  file(GLOB _gw_children LIST_DIRECTORIES true CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _gw_children)
  foreach(_gw_child ${_gw_children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_gw_child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_gw_child}/CMakeLists.txt)
      add_subdirectory(${_gw_child})
    endif()
  endforeach()
endmacro()
