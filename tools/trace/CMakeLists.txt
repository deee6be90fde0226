gw_executable(greenwave-trace SOURCES main.cpp decode_command.cpp stats_command.cpp e2e_command.cpp isotp_command.cpp monitor_command.cpp asc_commands.cpp signal_decode.cpp id_list.cpp
  bus_commands.cpp export_commands.cpp filter_check.cpp plot_command.cpp
  DEPS gw_trace gw_dbc gw_e2e gw_isotp gw_traj_cache gw_hal_factory)

# The Wireshark Lua dissector, generated from the DBC with the trace tool
# (tshark -X lua_script:<build>/generated/wireshark/greenwave.lua).
set(GW_WIRESHARK_LUA ${PROJECT_BINARY_DIR}/generated/wireshark/greenwave.lua CACHE INTERNAL "generated dissector")
add_custom_command(
  OUTPUT ${GW_WIRESHARK_LUA}
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/dbc_wireshark.py --dbc ${GW_DBC_FILE}
          --display-name can_dbc/greenwave.dbc --output ${GW_WIRESHARK_LUA}
  DEPENDS ${GW_DBC_FILE} ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/dbc_wireshark.py ${GW_DBC_CODEGEN_MODULES}
  COMMENT "Generating the Wireshark dissector greenwave.lua from greenwave.dbc"
  VERBATIM)
add_custom_target(gw_wireshark_dissector ALL DEPENDS ${GW_WIRESHARK_LUA})
add_dependencies(greenwave-trace gw_wireshark_dissector)
target_compile_definitions(greenwave-trace PRIVATE GW_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_signals.py")
