# Board support of the ECU image on an Arm MPS2 board with the AN500 FPGA image (Cortex-M7),
# as QEMU's mps2-an500 machine models it, and the two images built for it (docs/target.md):
#   greenwave-ecu-m7.elf   the ECU (firmware + SLCAN on UART0), joins a lockstep platoon run
#   greenwave-plan-m7.elf  the planner alone: one vehicle's DP plan and its cycle counts
# Each image has a map file and a size report per firmware folder (tools/target_size_report.py)
# written next to it, and fails to link if it does not fit the linker script's regions.
gw_firmware_library(gw_board_mps2_an500 SOURCES
  startup.S call_on_stack.S vectors.cpp systick_clock.cpp cmsdk_uart.cpp console.cpp semihosting.cpp
  task_stacks.cpp crypto_pool.cpp
  DEPS gw_hal gw_scheduler gw_ecu_node)

set(GW_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)

# gw_target_image(name SOURCES ... DEPS ...): an ELF for this board with its map and size report.
function(gw_target_image name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_compile_options(${name} PRIVATE ${GW_COMMON_WARNINGS} ${GW_FIRMWARE_FLAGS})
  # The board's objects are whole-archive: the vector table and the handlers are reached
  # only through the linker script's KEEP, not through a symbol the image references.
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive gw_board_mps2_an500 -Wl,--no-whole-archive ${A_DEPS})
  target_link_options(${name} PRIVATE -T${GW_BOARD_LINKER_SCRIPT} -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map
                      -Wl,--print-memory-usage)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${GW_BOARD_LINKER_SCRIPT})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/target_size_report.py
            --elf $<TARGET_FILE:${name}> --nm ${CMAKE_NM} --size ${CMAKE_SIZE}
            --source-root ${PROJECT_SOURCE_DIR} --out $<TARGET_FILE_DIR:${name}>/${name}.size.json
            --stack-usage-dir ${PROJECT_BINARY_DIR}
    VERBATIM)
endfunction()

gw_target_image(greenwave-plan-m7 SOURCES plan_image_main.cpp DEPS gw_ecu_app gw_ecu_node)
gw_target_image(greenwave-ecu-m7 SOURCES ecu_image_main.cpp DEPS gw_ecu_node gw_hal_lockstep gw_hal_slcan)
