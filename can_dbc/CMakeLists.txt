gw_add_subdirectories()

# DBC -> C++ codecs at build time (docs/spec.md §3.4). The DBC is the single source of truth; the
# header is never edited by hand. A DBC error stops the build with file:line: error: ...
set(GW_DBC_FILE ${CMAKE_CURRENT_SOURCE_DIR}/greenwave.dbc CACHE INTERNAL "greenwave DBC")
set(GW_DBC_CODEGEN ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/dbc_codegen.py CACHE INTERNAL "DBC generator")
set(GW_DBC_HEADER ${PROJECT_BINARY_DIR}/generated/can_dbc/greenwave_dbc.hpp)
file(GLOB GW_DBC_CODEGEN_MODULES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/*.py)
add_custom_command(
  OUTPUT ${GW_DBC_HEADER}
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${GW_DBC_CODEGEN} --dbc ${GW_DBC_FILE}
          --display-name can_dbc/greenwave.dbc --output ${GW_DBC_HEADER}
  DEPENDS ${GW_DBC_FILE} ${GW_DBC_CODEGEN_MODULES}
  COMMENT "Generating can_dbc/greenwave_dbc.hpp from greenwave.dbc"
  VERBATIM)
add_custom_target(gw_dbc_generate DEPENDS ${GW_DBC_HEADER})

# Header-only codecs: link gw_dbc and #include "can_dbc/greenwave_dbc.hpp".
add_library(gw_dbc INTERFACE)
target_include_directories(gw_dbc INTERFACE ${GW_FIRMWARE_INCLUDE_ROOT} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(gw_dbc gw_dbc_generate)
