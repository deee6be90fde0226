# `greenwave profile RUN_DIR`: the timing and memory profile of a bus run's ECUs.
gw_host_library(gw_profile SOURCES profile_report.cpp DEPS gw_scheduler fmt::fmt nlohmann_json::nlohmann_json)
