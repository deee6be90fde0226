// Transmit side: typed message -> hal::CanFrame, with the E2E alive counter and CRC stamped
// for every message the DBC protects (GwE2eDataId). One E2eSender per message keeps the
// counter sequence. Firmware-safe: fixed arrays, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "hal/can_frame.hpp"

namespace gw::fw {

class FrameEncoder {
 public:
  FrameEncoder();

  // Packs `m` into `out` (classic 11-bit frame, DBC DLC). For E2E messages the E2E_CRC and
  // E2E_Counter fields of `m` are ignored and replaced by the next counter and the CRC.
  // On failure (a value out of range) `out` is left unchanged and no counter is consumed.
  template <class Msg>
  dbc::Status encode(const Msg& m, hal::CanFrame& out);

  // SPaT of traffic light `light` (0..kSpatLightCount-1): the lights share one layout, so
  // the canonical SpatLight0 fields are sent under SpatLight<light>'s ID and E2E data ID.
  dbc::Status encode_spat_light(std::size_t light, const dbc::SpatLight0& m, hal::CanFrame& out);

  [[nodiscard]] std::uint8_t next_counter(std::size_t message_index) const {
    return senders_[message_index].next_counter();
  }

 private:
  E2eSender senders_[dbc::kMessageCount];
};

template <class Msg>
dbc::Status FrameEncoder::encode(const Msg& m, hal::CanFrame& out) {
  hal::CanFrame f;
  f.id = Msg::kId;
  f.len = Msg::kDlc;
  const dbc::Status s = dbc::pack(m, f.data);
  if (s != dbc::Status::ok) {
    return s;
  }
  if constexpr (Msg::kHasE2e) {
    static_assert(Msg::kE2eCrcByte == kE2eCrcByte && Msg::kE2eCounterBit == 8U * kE2eCounterByte,
                  "DBC E2E layout differs from firmware/e2e");
    (void)senders_[Msg::kIndex].protect(f.data, f.len);
  }
  out = f;
  return dbc::Status::ok;
}

// The host relays a V2V beacon from the predecessor's channel to the successor's channel
// with the bytes unchanged (only the identifier changes), so its E2E protection holds end to
// end from the predecessor ECU to the successor ECU (both IDs share one data ID).
[[nodiscard]] constexpr hal::CanFrame relay_v2v_beacon(const hal::CanFrame& tx) {
  hal::CanFrame rx = tx;
  rx.id = dbc::V2vBeaconRx::kId;
  return rx;
}
static_assert(dbc::V2vBeaconTx::kE2eDataId == dbc::V2vBeaconRx::kE2eDataId,
              "V2V relay relies on one data ID for tx and rx");

// One E2eSender (4 B) per DBC message (dbc::kMessageCount = 36) and room for a few more.
inline constexpr std::size_t kFrameEncoderBudgetBytes = 192;
static_assert(sizeof(FrameEncoder) <= kFrameEncoderBudgetBytes, "FrameEncoder exceeds its RAM budget");

}  // namespace gw::fw
