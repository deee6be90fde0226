#include "firmware/e2e/e2e_profile.hpp"

#include "firmware/e2e/crc8_sae_j1850.hpp"

namespace gw::fw {

std::uint8_t e2e_compute_crc(std::uint16_t data_id, const std::uint8_t* data, std::uint8_t len) {
  // Profile 1, data ID mode "both": low byte first, then high byte (AUTOSAR E2E, profile 1).
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFU),
                                    static_cast<std::uint8_t>(data_id >> 8U)};
  std::uint8_t crc = crc8_sae_j1850_update(0x00, id_bytes, 2);
  if (data != nullptr && len > 1U) {
    crc = crc8_sae_j1850_update(crc, data + 1, static_cast<std::size_t>(len - 1U));
  }
  return crc;
}

bool e2e_protect(std::uint16_t data_id, std::uint8_t counter, std::uint8_t* data, std::uint8_t len) {
  if (data == nullptr || len < kE2eMinLength) {
    return false;
  }
  const auto nibble = static_cast<std::uint8_t>(counter % kE2eCounterModulo);
  data[kE2eCounterByte] = static_cast<std::uint8_t>((data[kE2eCounterByte] & 0xF0U) | nibble);
  data[kE2eCrcByte] = e2e_compute_crc(data_id, data, len);
  return true;
}

bool E2eSender::protect(std::uint8_t* data, std::uint8_t len) {
  if (!e2e_protect(data_id_, counter_, data, len)) {
    return false;
  }
  counter_ = static_cast<std::uint8_t>((counter_ + 1U) % kE2eCounterModulo);
  return true;
}

}  // namespace gw::fw
