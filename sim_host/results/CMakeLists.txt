gw_host_library(gw_results SOURCES vehicle_metrics.cpp summary_writer.cpp staged_folder.cpp
  DEPS gw_model gw_plant fmt::fmt nlohmann_json::nlohmann_json)
