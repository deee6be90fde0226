// The frames the host puts on a vehicle's channel each tick (docs/bus_protocol.md), built
// from plant and signal state. Values are clamped to the DBC ranges first: a sensor
// saturates, it does not fall silent (a 300 m gap reads as the radar's 250 m maximum).
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "firmware/model/signal_timing.hpp"
#include "hal/can_frame.hpp"
#include "sim_host/plant/vehicle_plant.hpp"

namespace gw::sim {

// A SimSync: what it asks of the ECUs (Hold: the planning phase, time does not advance).
hal::CanFrame sim_sync_frame(std::uint32_t tick, double period_s, dbc::SimSyncCommand cmd);
hal::CanFrame vehicle_state_frame(gw::fw::FrameEncoder& enc, const PlantState& x);
// valid = false for the first vehicle (no target ahead).
hal::CanFrame radar_frame(gw::fw::FrameEncoder& enc, bool valid, double gap_m, double rel_speed_mps);
// SPaT of light `light` (0-based) at time t: phase and time to change per SignalTiming.
hal::CanFrame spat_frame(gw::fw::FrameEncoder& enc, std::size_t light, const gw::model::SignalTiming& timing,
                         double t_s);

}  // namespace gw::sim
