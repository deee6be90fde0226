// A minimal stand-in for the host simulator on inproc channels: hand-built frames to an
// EcuNode, and the frames it answered with, unpacked. Only what tests/ecu_node needs.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "hal/can_frame.hpp"
#include "hal/lockstep/lockstep_clock.hpp"
#include "hal/posix/posix_clock.hpp"
#include "hal/ringbus/inproc_bus.hpp"

namespace gw::fw::test {

// The host's SimSync (tick release) frame; not E2E-protected.
inline hal::CanFrame sim_sync_frame(std::uint32_t tick, dbc::SimSyncCommand cmd) {
  dbc::SimSync m;
  m.tick = tick;
  m.period_ms = 10;
  m.command = cmd;
  hal::CanFrame f;
  f.id = dbc::SimSync::kId;
  f.len = dbc::SimSync::kDlc;
  (void)dbc::pack(m, f.data);
  return f;
}

struct TestChannel {
  std::unique_ptr<hal::CanPort> host;
  std::unique_ptr<hal::CanPort> node;
  FrameEncoder enc;  // the host's E2E counters on this channel
  hal::PosixClock host_clock;  // measurement clocks of the node's lockstep clock
  std::unique_ptr<hal::LockstepClock> lockstep;

  explicit TestChannel(const std::string& name) {
    std::string err;
    host = hal::open_inproc_port(name, err);
    node = hal::open_inproc_port(name, err);
    if (!host || !node) throw std::runtime_error("inproc: " + err);
    use_host_clock(host_clock);
  }
  // The node's side in lockstep, as the ECU image has it: the SimSync clock over the node's
  // port, with execution time measured on `measure`.
  void use_host_clock(const hal::Clock& measure) {
    lockstep = std::make_unique<hal::LockstepClock>(*node, measure, std::uint64_t{10'000'000});
  }
  hal::CanPort& ecu_port() { return lockstep->port(); }
  hal::LockstepClock& ecu_clock() { return *lockstep; }

  template <class Msg>
  hal::CanFrame frame(const Msg& m) {
    hal::CanFrame f;
    if (enc.encode(m, f) != dbc::Status::ok) throw std::runtime_error(std::string("encode ") + Msg::kName);
    return f;
  }
  void send(const hal::CanFrame& f) {
    if (host->send(f) != hal::Status::ok) throw std::runtime_error("host send");
  }
  void state(double s, double v, double a) {
    dbc::VehicleState m;
    m.position = s;
    m.speed = v;
    m.accel = a;
    send(frame(m));
  }
  void radar(bool valid, double gap, double rel) {
    dbc::Radar m;
    m.valid = valid ? dbc::Valid::valid : dbc::Valid::no_target;
    m.gap = gap;
    m.rel_speed = rel;
    send(frame(m));
  }
  void beacon(double u, double a, double v, double s) {
    dbc::V2vBeaconRx m;
    m.role = dbc::Role::leader;
    m.input = u;
    m.accel = a;
    m.speed = v;
    m.position = s;
    send(frame(m));
  }
  void sync(std::uint32_t tick, dbc::SimSyncCommand cmd) { send(sim_sync_frame(tick, cmd)); }
  // Everything the node sent since the last call.
  std::vector<hal::CanFrame> drain() {
    std::vector<hal::CanFrame> out;
    hal::CanFrame f;
    while (host->receive(f, 0) == hal::Status::ok) out.push_back(f);
    return out;
  }
};

template <class Msg>
std::vector<Msg> unpack_all(const std::vector<hal::CanFrame>& frames) {
  std::vector<Msg> out;
  for (const auto& f : frames) {
    if (f.id != Msg::kId) continue;
    Msg m;
    if (dbc::unpack(f.data, f.len, m) != dbc::Status::ok) throw std::runtime_error("unpack");
    out.push_back(m);
  }
  return out;
}

inline std::vector<std::uint32_t> ids(const std::vector<hal::CanFrame>& frames) {
  std::vector<std::uint32_t> out;
  for (const auto& f : frames) out.push_back(f.id);
  return out;
}

}  // namespace gw::fw::test
