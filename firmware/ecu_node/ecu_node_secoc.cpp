// EcuNode and SecOC (docs/secoc.md): every received frame passes the SecOC gate before the
// decoder; the own beacon is followed by its cryptographic PDU; SecOcDiag reports the counters.
#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/ecu_node/node_signal.hpp"

namespace gw::fw {

namespace {
template <class T>
T sat(std::uint32_t v, std::uint32_t max) {
  return static_cast<T>(v > max ? max : v);
}
}  // namespace

// The node's bus time for freshness: the latest SimSync's phase and tick.
std::uint32_t EcuNode::secoc_anchor() const {
  return secoc::anchor(state_.sync.run(), state_.sync.tick());
}

bool EcuNode::handle_frame(const hal::CanFrame& f) {
  sat_inc(state_.frames_received);
  hal::CanFrame verified;
  switch (secoc_rx_.on_frame(f, state_.sync.seen(), secoc_anchor(), verified)) {
    case secoc::RxVerdict::pass: return decode_frame(f);
    case secoc::RxVerdict::verified: return decode_frame(verified);
    case secoc::RxVerdict::held:
    case secoc::RxVerdict::rejected: break;
  }
  return false;
}

void EcuNode::send_secured_beacon(const dbc::V2vBeaconTx& m) {
  hal::CanFrame f;
  if (encoder_.encode(m, f) != dbc::Status::ok || port_.send(f) != hal::Status::ok) {
    sat_inc(state_.counters.tx_failures);
    return;
  }
  if (!opt_.secoc.enabled) return;
  hal::CanFrame a;
  if (!beacon_signer_.sign<dbc::V2vAuthTx>(f, dbc::V2vBeaconTx::kE2eDataId, beacon_fv_, secoc_anchor(),
                                           dbc::V2vAuthTx::kId, a) ||
      port_.send(a) != hal::Status::ok) {
    sat_inc(state_.counters.tx_failures);
  }
}

// Once a second after release (with EcuDiag), and at once when an alarm rises.
void EcuNode::send_secoc_diag(bool periodic_due) {
  if (!opt_.secoc.enabled) return;
  const secoc::RxCounters& c = secoc_rx_.counters();
  const std::uint32_t alarms = c.spat_alarms + c.beacon_alarms;
  if (!periodic_due && alarms == state_.secoc_alarms_reported) return;
  state_.secoc_alarms_reported = alarms;
  dbc::SecOcDiag m;
  m.node_id = node_id<dbc::SecOcDiag>(app_.calibration().node_index);
  m.spat_mac_fail = sat<std::uint16_t>(c.mac_fail_spat, 65535U);
  m.beacon_mac_fail = sat<std::uint16_t>(c.mac_fail_beacon, 65535U);
  m.replays = sat<std::uint8_t>(c.replay_spat + c.replay_beacon, 255U);
  m.unpaired = sat<std::uint8_t>(c.unpaired, 255U);
  m.spat_alarm = secoc_rx_.spat_alarm() ? dbc::SpatAlarm::alarm : dbc::SpatAlarm::ok;
  m.beacon_alarm = secoc_rx_.beacon_alarm() ? dbc::BeaconAlarm::alarm : dbc::BeaconAlarm::ok;
  hal::CanFrame f;
  if (encoder_.encode(m, f) != dbc::Status::ok || port_.send(f) != hal::Status::ok) sat_inc(state_.counters.tx_failures);
}

}  // namespace gw::fw
