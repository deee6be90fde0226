# The ECU image for a microcontroller board (included by the top-level CMakeLists.txt when
# cross-compiling, the `cortex-m7` preset with cmake/toolchain-cortex-m7.cmake). Builds the
# same firmware libraries as the host build, mbedTLS's AES/CMAC from Debian's source
# package, and the board's images (hal/board/mps2_an500). docs/target.md.
enable_language(C ASM)

# The DBC generator runs on the build machine.
set(GREENWAVE_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Interpreter with Debian's python3-* packages")

# mbedTLS sources: Debian's source package, unpacked by tools/bootstrap (`apt-get source
# mbedtls`) into build/src/. Only the cipher layer, AES and CMAC are compiled, with the
# image's own configuration (hal/board/mbedtls/gw_mbedtls_config.h).
set(GREENWAVE_MBEDTLS_SOURCE_DIR "" CACHE PATH "Unpacked mbedTLS source tree (default: the newest build/src/mbedtls-*)")
if(NOT GREENWAVE_MBEDTLS_SOURCE_DIR)
  file(GLOB _gw_mbedtls_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/build/src/mbedtls-*)
  list(SORT _gw_mbedtls_dirs)
  list(FILTER _gw_mbedtls_dirs INCLUDE REGEX "mbedtls-[0-9.]+$")
  if(_gw_mbedtls_dirs)
    list(GET _gw_mbedtls_dirs -1 GREENWAVE_MBEDTLS_SOURCE_DIR)
  endif()
endif()
if(NOT EXISTS "${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/cmac.c")
  message(FATAL_ERROR "mbedTLS sources not found (looked for build/src/mbedtls-<version>/library/cmac.c): "
                      "run tools/bootstrap, which unpacks Debian's source package with `apt-get source mbedtls`, "
                      "or set -DGREENWAVE_MBEDTLS_SOURCE_DIR=<unpacked tree>")
endif()
message(STATUS "mbedTLS for the target from ${GREENWAVE_MBEDTLS_SOURCE_DIR}")
add_library(gw_mbedcrypto_target STATIC
  ${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/aes.c
  ${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/cipher.c
  ${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/cipher_wrap.c
  ${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/cmac.c
  ${GREENWAVE_MBEDTLS_SOURCE_DIR}/library/platform_util.c)
target_include_directories(gw_mbedcrypto_target SYSTEM PUBLIC ${GREENWAVE_MBEDTLS_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/hal/board/mbedtls)
target_compile_definitions(gw_mbedcrypto_target PUBLIC MBEDTLS_CONFIG_FILE="gw_mbedtls_config.h")
target_compile_options(gw_mbedcrypto_target PRIVATE -O2)
set(GW_MBEDCRYPTO gw_mbedcrypto_target)

# A dp_slice on the Cortex-M7: 4 DP units (paper-route units cost up to ≈ 133 000 instructions,
# so 4 are ≤ 600 µs at 600 MHz), 8 per period (8 × 600 µs with control and planning in 10 ms);
# docs/target.md "Slices".
set(GREENWAVE_DP_UNITS_PER_SLICE 4 CACHE STRING "DP work units per dp_slice" FORCE)
set(GREENWAVE_DP_SLICES_PER_PERIOD 8 CACHE STRING "dp_slice slices per 10 ms period" FORCE)
gw_generate_platform_config()

add_subdirectory(can_dbc)
add_subdirectory(firmware)
add_subdirectory(hal)
