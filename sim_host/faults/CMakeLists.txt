# Fault injection of a bus run (docs/campaigns.md): the seeded fault spec and the injector the
# host simulator passes every frame through.
gw_host_library(gw_faults SOURCES fault_spec.cpp fault_injector.cpp DEPS gw_host_sim gw_can_codec gw_e2e nlohmann_json::nlohmann_json fmt::fmt)
