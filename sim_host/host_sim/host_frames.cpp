#include "sim_host/host_sim/host_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

namespace {

template <class Msg>
hal::CanFrame encode_or_throw(gw::fw::FrameEncoder& enc, const Msg& m) {
  hal::CanFrame f;
  const auto st = enc.encode(m, f);
  if (st != dbc::Status::ok)
    throw std::logic_error(fmt::format("host: cannot encode {}: {}", Msg::kName, dbc::to_string(st)));
  return f;
}

}  // namespace

hal::CanFrame sim_sync_frame(std::uint32_t tick, double period_s, dbc::SimSyncCommand cmd) {
  dbc::SimSync m;
  m.tick = tick;
  m.period_ms = static_cast<std::uint8_t>(std::clamp(std::lround(period_s * 1000.0), long{dbc::SimSync::kPeriodMsMin},
                                                     long{dbc::SimSync::kPeriodMsMax}));
  m.command = cmd;
  hal::CanFrame f;
  f.id = dbc::SimSync::kId;
  f.len = dbc::SimSync::kDlc;
  (void)dbc::pack(m, f.data);  // every field is in range by construction
  return f;
}

hal::CanFrame vehicle_state_frame(gw::fw::FrameEncoder& enc, const PlantState& x) {
  dbc::VehicleState m;
  m.speed = x.v_mps;
  m.accel = x.a_mps2;
  m.position = x.s_m;
  return encode_or_throw(enc, dbc::saturated(m));
}

hal::CanFrame radar_frame(gw::fw::FrameEncoder& enc, bool valid, double gap_m, double rel_speed_mps) {
  dbc::Radar m;
  m.valid = valid ? dbc::Valid::valid : dbc::Valid::no_target;
  m.gap = valid ? gap_m : 0.0;
  m.rel_speed = valid ? rel_speed_mps : 0.0;
  return encode_or_throw(enc, dbc::saturated(m));
}

hal::CanFrame spat_frame(gw::fw::FrameEncoder& enc, std::size_t light, const gw::model::SignalTiming& timing,
                         double t_s) {
  dbc::SpatLight0 m;
  m.phase = timing.is_green(t_s) ? dbc::Phase::green : dbc::Phase::red;
  m.time_to_change = timing.time_to_change(t_s);
  m.stop_line_position = static_cast<std::uint16_t>(std::clamp(std::lround(timing.position_m),
                                                               long{dbc::SpatLight0::kStopLinePositionMin},
                                                               long{dbc::SpatLight0::kStopLinePositionMax}));
  m.green_duration = timing.green_s;
  m.red_duration = timing.red_s;
  hal::CanFrame f;
  const auto st = enc.encode_spat_light(light, dbc::saturated(m), f);
  if (st != dbc::Status::ok)
    throw std::logic_error(fmt::format("host: cannot encode SpatLight{}: {}", light, dbc::to_string(st)));
  return f;
}

}  // namespace gw::sim
