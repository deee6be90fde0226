// The two halves of SecOC every sender and receiver share: the authenticator over a PDU and
// the freshness value, and the freshness value itself (docs/secoc.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/secoc/cmac.hpp"
#include "firmware/secoc/secoc_config.hpp"

namespace gw::fw::secoc {

// Bytes CMAC'd for one PDU: DataToAuthenticator = data ID (16 bit) | authentic PDU | complete
// freshness value (32 bit), big-endian (AUTOSAR SWS_SecOC_00031). The data ID is the DBC's
// GwE2eDataId of the message, shared by V2vBeaconTx and V2vBeaconRx so a relayed beacon keeps
// its MAC.
inline constexpr std::size_t kMaxAuthenticated = 2 + 64 + 4;

// The first kMacTxBits bits of the CMAC (SecOC truncates to the most significant bits), as the
// DBC's Mac integer (first byte most significant). ok = false if the CMAC failed.
std::uint32_t truncated_mac(Cmac& cmac, std::uint16_t data_id, const std::uint8_t* pdu, std::size_t len,
                            std::uint32_t freshness, bool& ok);

// The complete freshness value whose kFreshnessTxBits least significant bits are `truncated`
// and which lies closest to the receiver's anchor (within ± 2^23 ticks = 23 h). A sender's
// value never differs from the receiver's anchor by more than a few cycles.
std::uint32_t reconstruct_freshness(std::uint32_t truncated, std::uint32_t anchor);

// The sender's monotonic counter of one PDU: every PDU takes the next value, never below the
// sender's current anchor. A restarted sender thus resumes above every value it sent before
// its restart (those were ≤ the anchor at their time), without non-volatile memory.
class FreshnessCounter {
 public:
  std::uint32_t next(std::uint32_t anchor) {
    const std::uint32_t v = any_ && last_ + 1U > anchor ? last_ + 1U : anchor;
    last_ = v;
    any_ = true;
    return v;
  }
  std::uint32_t last() const { return last_; }

 private:
  std::uint32_t last_ = 0;
  bool any_ = false;
};

inline constexpr std::uint32_t kFreshnessTxMask = (std::uint32_t{1} << kFreshnessTxBits) - 1U;

}  // namespace gw::fw::secoc
