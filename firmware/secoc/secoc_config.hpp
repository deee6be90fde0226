// SecOC-style authentication of SPaT and V2V beacons (AUTOSAR SecOC, "Specification of Secure
// Onboard Communication", R20-11): the authentic PDU (SpatLightK, V2vBeaconTx/Rx) is sent as
// before and followed by its own cryptographic PDU (SpatAuthK, V2vAuthTx/Rx) carrying a message
// link, the truncated freshness value and the truncated MAC (SecOC's "secured I-PDU with
// separate authentic and cryptographic PDU", SecOCUseMessageLink). docs/secoc.md has the why.
// Named parameters of the scheme; the layouts are the DBC's (can_dbc/greenwave.dbc).
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw::secoc {

// AES-128 key (NIST SP 800-38B CMAC with AES-128, RFC 4493).
struct Key {
  std::uint8_t bytes[16] = {};
};

// What one ECU image is provisioned with (docs/secoc.md "Keys"): the key it signs its own
// beacons with, the key of its predecessor (to verify the beacons it follows) and the key of
// the traffic lights (to verify SPaT). Nothing else: an ECU cannot sign as another vehicle.
struct Provision {
  bool enabled = false;
  Key spat{};
  Key own{};
  Key predecessor{};
  bool has_predecessor = false;  // vehicle 1 follows nobody
};

// Bits of the freshness value and MAC on the bus (the DBC's Freshness and Mac signals).
inline constexpr unsigned kFreshnessTxBits = 24;
inline constexpr unsigned kMacTxBits = 32;

// Freshness anchor (docs/secoc.md "Freshness"): the bus time of the lockstep protocol in ticks,
// Hold ticks counted from 0, Run ticks from kRunAnchorBase. Hold ticks are bounded far below
// it (2^20 ticks = 2.9 h of planning at 10 ms), so the anchor rises monotonically over a run.
inline constexpr std::uint32_t kRunAnchorBase = std::uint32_t{1} << 20;
constexpr std::uint32_t anchor(bool run, std::uint32_t tick) { return run ? kRunAnchorBase + tick : tick; }

// A PDU whose freshness value is older than this many ticks of the receiver's anchor is stale
// (replayed or delayed beyond use): 100 ticks = 1 s, twice the E2E timeout of beacon and SPaT
// (5 cycles of 100 ms), so a PDU the E2E layer still accepts is never refused as stale.
inline constexpr std::uint32_t kFreshnessWindowTicks = 100;

// Diagnostic debouncing, counter based as AUTOSAR Dem (DemDebounceCounterBased): each failed
// verification adds kDebounceFailStep, each verified PDU subtracts 1 (floor 0); the alarm rises
// at kDebounceAlarmLevel (3 failures in a row) and heals at 0.
inline constexpr std::uint8_t kDebounceFailStep = 2;
inline constexpr std::uint8_t kDebounceAlarmLevel = 6;
inline constexpr std::uint8_t kDebounceMax = 12;

}  // namespace gw::fw::secoc
