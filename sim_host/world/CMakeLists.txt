# The World seam: plant interface, greenwave's built-in plant, metrics and series recording.
gw_host_library(gw_world SOURCES world.cpp builtin_plant.cpp platoon_layout.cpp
  DEPS gw_plant gw_results gw_scenario)
