// Receive side of SecOC, in front of the frame decoder (AUTOSAR order: SecOC verifies the PDU
// before COM and E2E see it). A secured authentic PDU (SpatLightK, V2vBeaconRx) is held until
// its cryptographic PDU (SpatAuthK, V2vAuthRx) comes; only a PDU whose MAC verifies under the
// sender's key with a fresh freshness value is released to the decoder. Every failure is
// dropped and counted by what it is; a debounced alarm per input names a sustained attack.
// Firmware rules: fixed arrays, no heap after init, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/secoc/authenticator.hpp"
#include "firmware/secoc/secoc_config.hpp"
#include "hal/can_frame.hpp"

namespace gw::fw::secoc {

enum class RxVerdict : std::uint8_t {
  pass,      // not a secured PDU: decode it as usual
  held,      // secured authentic PDU, waiting for its cryptographic PDU
  verified,  // a cryptographic PDU verified the held PDU: decode `verified`
  rejected,  // dropped and counted (RxCounters)
};

// Saturating counters; "spat" = the traffic lights' PDUs, "beacon" = the predecessor's.
struct RxCounters {
  std::uint32_t verified_spat = 0;
  std::uint32_t verified_beacon = 0;
  std::uint32_t mac_fail_spat = 0;     // MAC wrong: forged (no or another key) or corrupted
  std::uint32_t mac_fail_beacon = 0;   // includes a beacon signed by another vehicle (forged sender)
  std::uint32_t replay_spat = 0;       // MAC right, freshness not newer than the last accepted or stale
  std::uint32_t replay_beacon = 0;
  std::uint32_t unpaired = 0;          // authentic PDU replaced before its MAC came / MAC without its PDU or link
  std::uint32_t no_reference = 0;      // before the first SimSync: no anchor to judge freshness by
  std::uint32_t malformed = 0;         // wrong length / format of a secured or cryptographic PDU
  std::uint32_t spat_alarms = 0;       // rising edges of the SPaT alarm (a diagnostic, docs/secoc.md)
  std::uint32_t beacon_alarms = 0;
};

// Bytes of a secured authentic PDU (every one is a classic 8-byte frame in the DBC).
inline constexpr std::uint8_t kHeldBytes = 8;
inline constexpr std::size_t kHeldPerPdu = 4;
static_assert(dbc::SpatLight0::kDlc == kHeldBytes && dbc::V2vBeaconRx::kDlc == kHeldBytes,
              "secured PDUs are held in 8 bytes");

class Receiver {
 public:
  // Init only. With prov.enabled false every frame passes (kPass).
  void init(const Provision& prov);
  bool enabled() const { return enabled_; }

  // One received frame. anchor_valid = the node has seen a SimSync (anchor = its bus time).
  RxVerdict on_frame(const hal::CanFrame& f, bool anchor_valid, std::uint32_t anchor, hal::CanFrame& verified);

  // Raised at kDebounceAlarmLevel, held until the debounce counter is back at 0 (hysteresis).
  bool spat_alarm() const { return spat_alarm_latched_; }
  bool beacon_alarm() const { return beacon_alarm_latched_; }
  const RxCounters& counters() const { return c_; }

 private:
  // A held authentic PDU: its identifier is the slot's; the bytes are the DBC's 8.
  struct Held {
    bool valid = false;
    std::uint8_t len = 0;
    std::uint8_t data[kHeldBytes] = {};
  };
  // Up to kHeldPerPdu authentic PDUs wait per secured message, told apart by their link (E2E
  // counter), the oldest replaced first: a forged PDU squeezed in between a genuine PDU and its
  // MAC does not push the genuine one out (it would need kHeldPerPdu of them in that gap).
  struct Slot {
    std::uint32_t id = 0;
    Held held[kHeldPerPdu] = {};
    std::uint8_t next = 0;  // the entry replaced next when none is free
    bool have_fv = false;
    std::uint32_t last_fv = 0;
  };
  RxVerdict on_auth(Slot& slot, bool spat, const hal::CanFrame& f, bool anchor_valid, std::uint32_t anchor,
                    hal::CanFrame& verified);
  void hold(Slot& s, const hal::CanFrame& f);
  void fail(bool spat);
  void pass(bool spat);
  static void inc(std::uint32_t& c) {
    if (c < UINT32_MAX) ++c;
  }

  bool enabled_ = false;
  Cmac spat_cmac_;
  Cmac beacon_cmac_;
  bool has_beacon_key_ = false;
  Slot spat_[dbc::kSpatLightCount] = {};
  Slot beacon_{};
  std::uint8_t spat_debounce_ = 0;
  std::uint8_t beacon_debounce_ = 0;
  bool spat_alarm_latched_ = false;
  bool beacon_alarm_latched_ = false;
  RxCounters c_{};
};

static_assert(dbc::kSpatLightCount == dbc::kSpatAuthCount, "one SpatAuthK per SpatLightK");

}  // namespace gw::fw::secoc
