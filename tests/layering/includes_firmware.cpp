// Layering control: with the same include path, the firmware's own layers compile.
#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/lockstep/lockstep_clock.hpp"

int probe() { return static_cast<int>(gw::dbc::SimSync::kId); }
