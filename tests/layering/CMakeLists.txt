# Build-enforced layering (docs/architecture.md): a firmware target's include path holds only
# firmware/, hal/ and can_dbc/, so #include "sim_host/..." does not compile there. Both probes
# are compiled with exactly the include path of the firmware target gw_ecu_node: the control
# compiles, the probe does not (so the failure is the layering, not a broken command).
set(_gw_fw_includes "-I$<JOIN:$<TARGET_PROPERTY:gw_ecu_node,INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>")
add_test(NAME layering.firmware_cannot_include_sim_host
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${_gw_fw_includes}
          ${CMAKE_CURRENT_SOURCE_DIR}/includes_sim_host.cpp
  COMMAND_EXPAND_LISTS)
set_tests_properties(layering.firmware_cannot_include_sim_host PROPERTIES
  PASS_REGULAR_EXPRESSION "sim_host/scenario/scenario.hpp: No such file or directory")
add_test(NAME layering.firmware_includes_its_own_layers
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${_gw_fw_includes}
          ${CMAKE_CURRENT_SOURCE_DIR}/includes_firmware.cpp
  COMMAND_EXPAND_LISTS)
