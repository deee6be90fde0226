# The host's side of a target ECU image (docs/target.md): its calibration sector and the QEMU
# command line of the mps2-an500 board.
gw_host_library(gw_target SOURCES target_image.cpp qemu_run.cpp console_lines.cpp target_report.cpp DEPS gw_runner gw_scenario gw_ecu_node fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(gw_target PRIVATE GREENWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
