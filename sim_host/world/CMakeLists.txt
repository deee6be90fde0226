# The World seam: plant interface, greenwave's built-in plant, metrics and series recording.
gw_host_library(gw_world SOURCES world.cpp builtin_plant.cpp platoon_layout.cpp light_change.cpp
  DEPS gw_plant gw_results gw_scenario)

# The SUMO plant on Debian's sumo: libsumocpp (embedded) and libtracicpp (TraCI client), one
# translation unit each (they share their headers). tools/bootstrap installs the package.
find_path(GW_SUMO_INCLUDE_DIR libsumo/libsumo.h)
find_library(GW_LIBSUMOCPP sumocpp)
find_library(GW_LIBTRACICPP tracicpp)
if(NOT GW_SUMO_INCLUDE_DIR OR NOT GW_LIBSUMOCPP OR NOT GW_LIBTRACICPP)
  message(FATAL_ERROR "SUMO's C++ libraries (libsumocpp, libtracicpp, libsumo/*.h) are missing: run tools/bootstrap "
                      "(Debian package sumo)")
endif()
gw_host_library(gw_world_sumo SOURCES sumo_plant.cpp sumo_corridor.cpp sumo_side_streets.cpp sumo_plant_libsumo.cpp sumo_plant_libtraci.cpp
  DEPS gw_world gw_model fmt::fmt ${GW_LIBSUMOCPP} ${GW_LIBTRACICPP})
target_include_directories(gw_world_sumo SYSTEM PUBLIC ${GW_SUMO_INCLUDE_DIR})
