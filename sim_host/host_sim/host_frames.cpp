#include "sim_host/host_sim/host_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

namespace {

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

template <class Msg>
hal::CanFrame encode_or_throw(gw::fw::FrameEncoder& enc, const Msg& m) {
  hal::CanFrame f;
  const auto st = enc.encode(m, f);
  if (st != dbc::Status::kOk)
    throw std::logic_error(fmt::format("host: cannot encode {}: {}", Msg::kName, dbc::to_string(st)));
  return f;
}

// The DBC has Run/Stop/Reset; Hold (docs/bus_protocol.md) is carried as its own value when the
// DBC defines it, otherwise as Reset, the value the ECU treats as "no time advance".
template <class E>
constexpr E hold_value() {
  if constexpr (requires { E::kHold; }) {
    return E::kHold;
  } else {
    return E::kReset;
  }
}

}  // namespace

hal::CanFrame sim_sync_frame(std::uint32_t tick, double period_s, SyncCommand cmd) {
  dbc::SimSync m;
  m.tick = tick;
  m.period_ms = static_cast<std::uint8_t>(clamp(std::lround(period_s * 1000.0), 1, 255));
  m.command = cmd == SyncCommand::run    ? dbc::SimSyncCommand::kRun
              : cmd == SyncCommand::stop ? dbc::SimSyncCommand::kStop
                                         : hold_value<dbc::SimSyncCommand>();
  hal::CanFrame f;
  f.id = dbc::SimSync::kId;
  f.len = dbc::SimSync::kDlc;
  (void)dbc::pack(m, f.data);  // every field is in range by construction
  return f;
}

hal::CanFrame vehicle_state_frame(gw::fw::FrameEncoder& enc, const PlantState& x) {
  dbc::VehicleState m;
  m.speed = clamp(x.v_mps, 0.0, 40.95);
  m.accel = clamp(x.a_mps2, -10.0, 10.0);
  m.position = clamp(x.s_m, -200.0, 10000.0);
  return encode_or_throw(enc, m);
}

hal::CanFrame radar_frame(gw::fw::FrameEncoder& enc, bool valid, double gap_m, double rel_speed_mps) {
  dbc::Radar m;
  m.valid = valid ? dbc::RadarValid::kValid : dbc::RadarValid::kNoTarget;
  m.gap = valid ? clamp(gap_m, 0.0, 250.0) : 0.0;
  m.rel_speed = valid ? clamp(rel_speed_mps, -40.0, 40.0) : 0.0;
  return encode_or_throw(enc, m);
}

hal::CanFrame spat_frame(gw::fw::FrameEncoder& enc, std::size_t light, const gw::model::SignalTiming& timing,
                         double t_s) {
  dbc::SpatLight0 m;
  m.phase = timing.is_green(t_s) ? dbc::SpatLight0Phase::kGreen : dbc::SpatLight0Phase::kRed;
  m.time_to_change = clamp(timing.time_to_change(t_s), 0.0, 204.7);
  m.stop_line_position = static_cast<std::uint16_t>(clamp(std::lround(timing.position_m), 0, 10000));
  m.green_duration = clamp(timing.green_s, 0.0, 204.7);
  m.red_duration = clamp(timing.red_s, 0.0, 204.7);
  hal::CanFrame f;
  const auto st = enc.encode_spat_light(light, m, f);
  if (st != dbc::Status::kOk)
    throw std::logic_error(fmt::format("host: cannot encode SpatLight{}: {}", light, dbc::to_string(st)));
  return f;
}

}  // namespace gw::sim
