# Lookup-table trajectory cache: fixed-point tables, their CRC-protected wire form, LRU slots.
gw_firmware_library(gw_traj_cache SOURCES crc32.cpp trajectory_table.cpp trajectory_cache.cpp
  DEPS gw_planner)
