# The broadcast-ring core and its two users: ubus: (shared memory, multi-process, the
# embedded default) and inproc: (heap, unit tests); wake groups for both.
gw_host_library(gw_hal_ring SOURCES ring_layout.cpp ring_port.cpp wake_group.cpp DEPS gw_hal Threads::Threads)
gw_host_library(gw_hal_inproc SOURCES inproc_bus.cpp DEPS gw_hal_ring gw_bus_uri)
gw_host_library(gw_hal_ubus SOURCES ubus.cpp shm_segment.cpp DEPS gw_hal_ring gw_bus_uri)
