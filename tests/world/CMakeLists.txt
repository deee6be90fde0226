# The World seam (built-in plant) and the SUMO plant on Debian's SUMO (offline).
gw_test(world_test SOURCES world_test.cpp DEPS gw_world gw_scenario)
