// Transmit side of SecOC: the cryptographic PDU for an authentic PDU just sent.
#pragma once

#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/secoc/authenticator.hpp"
#include "hal/can_frame.hpp"

namespace gw::fw::secoc {

class Signer {
 public:
  // Init only (mbedTLS sets up its state here).
  bool init(const Key& key) { return cmac_.set_key(key); }
  bool ready() const { return cmac_.ready(); }

  // The cryptographic PDU (layout AuthMsg: V2vAuthTx, or SpatAuth0 for every SpatAuthK) of the
  // authentic `pdu` (its DBC data ID `data_id`), under identifier auth_id, with the next
  // freshness value of `fv` at the sender's anchor. False (nothing built) if CMAC failed.
  template <class AuthMsg>
  bool sign(const hal::CanFrame& pdu, std::uint16_t data_id, FreshnessCounter& fv, std::uint32_t anchor,
            std::uint32_t auth_id, hal::CanFrame& out) {
    const std::uint32_t v = fv.next(anchor);
    bool ok = false;
    AuthMsg m;
    m.mac = truncated_mac(cmac_, data_id, pdu.data, pdu.len, v, ok);
    if (!ok) return false;
    m.link = static_cast<std::uint8_t>(pdu.len > kE2eCounterByte ? pdu.data[kE2eCounterByte] & 0x0FU : 0U);
    m.freshness = v & kFreshnessTxMask;
    hal::CanFrame f;
    f.id = auth_id;
    f.len = AuthMsg::kDlc;
    if (dbc::pack(m, f.data) != dbc::Status::ok) return false;
    out = f;
    return true;
  }

 private:
  Cmac cmac_;
};

}  // namespace gw::fw::secoc
