#include "firmware/secoc/authenticator.hpp"

namespace gw::fw::secoc {

std::uint32_t truncated_mac(Cmac& cmac, std::uint16_t data_id, const std::uint8_t* pdu, std::size_t len,
                            std::uint32_t freshness, bool& ok) {
  std::uint8_t buf[kMaxAuthenticated] = {};
  if (len > 64) {
    ok = false;
    return 0;
  }
  std::size_t n = 0;
  buf[n++] = static_cast<std::uint8_t>(data_id >> 8U);
  buf[n++] = static_cast<std::uint8_t>(data_id & 0xFFU);
  for (std::size_t i = 0; i < len; ++i) buf[n++] = pdu[i];
  for (unsigned s = 24;; s -= 8U) {
    buf[n++] = static_cast<std::uint8_t>((freshness >> s) & 0xFFU);
    if (s == 0) break;
  }
  std::uint8_t full[16] = {};
  ok = cmac.mac(buf, n, full);
  std::uint32_t v = 0;
  for (unsigned i = 0; i < kMacTxBits / 8U; ++i) v = (v << 8U) | full[i];
  return v;
}

std::uint32_t reconstruct_freshness(std::uint32_t truncated, std::uint32_t anchor) {
  constexpr std::uint32_t span = kFreshnessTxMask + 1U;
  constexpr std::uint32_t half = span / 2U;
  std::uint32_t v = (anchor & ~kFreshnessTxMask) | (truncated & kFreshnessTxMask);
  if (v > anchor && v - anchor > half && v >= span) v -= span;
  else if (v < anchor && anchor - v > half && v <= UINT32_MAX - span) v += span;
  return v;
}

}  // namespace gw::fw::secoc
