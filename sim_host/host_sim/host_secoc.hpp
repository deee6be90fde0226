// The host's part of SecOC (docs/secoc.md): it plays the traffic lights, so it signs every
// SpatLightK it sends with the lights' key (SpatAuthK right after it), and it relays each
// vehicle's V2vAuthTx with the beacon it belongs to (V2vAuthRx right after the V2vBeaconRx,
// bytes unchanged; the pair is matched by the message link, the beacon's E2E counter). The
// host holds no vehicle key: it cannot sign a beacon.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "firmware/secoc/signer.hpp"
#include "hal/can_frame.hpp"

namespace gw::sim {

class HostSecOc {
 public:
  HostSecOc(const gw::fw::secoc::Key& spat_key, std::size_t channels);

  // The SpatAuthK frame for the SpatLightK frame `spat` (light 0-based) sent on channel k.
  bool spat_auth(std::size_t k, std::size_t light, const hal::CanFrame& spat, std::uint32_t anchor, hal::CanFrame& out);
  // A V2vAuthTx frame received from the ECU on channel k.
  void on_beacon_auth(std::size_t k, const hal::CanFrame& auth_tx);
  // The V2vAuthRx to send after the relayed beacon `beacon_rx` of the vehicle on channel
  // from_k, if its V2vAuthTx came (matched by link; each is used once).
  bool beacon_auth(std::size_t from_k, const hal::CanFrame& beacon_rx, hal::CanFrame& out);

 private:
  struct Pending {
    bool valid = false;
    hal::CanFrame frame{};
  };
  std::unique_ptr<gw::fw::secoc::Signer> signer_;
  std::vector<std::vector<gw::fw::secoc::FreshnessCounter>> spat_fv_;  // [channel][light]
  std::vector<std::vector<Pending>> beacon_auth_;                     // [channel][link 0..15]
};

}  // namespace gw::sim
