// End-to-end protection of safety-relevant CAN frames after AUTOSAR E2E profile 1
// (variant "data ID both bytes", as profile 11 does for CAN):
//   byte 0          CRC-8 SAE J1850 (init 0x00, no final XOR; see crc8_sae_j1850.hpp)
//   byte 1 bits 0-3 alive counter 0..14 (15 is invalid, the counter wraps 14 -> 0)
//   CRC input       data ID low byte, data ID high byte, then payload bytes 1..len-1
// The layout matches the DBC's E2E_CRC (0|8@1+) and E2E_Counter (8|4@1+) signals, which the
// generator enforces for every message with a GwE2eDataId.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

inline constexpr std::uint8_t kE2eCounterModulo = 15;  // counter values 0..14
inline constexpr std::uint8_t kE2eCrcByte = 0;
inline constexpr std::uint8_t kE2eCounterByte = 1;
inline constexpr std::uint8_t kE2eMinLength = 2;

// CRC over the data ID and the payload without the CRC byte.
[[nodiscard]] std::uint8_t e2e_compute_crc(std::uint16_t data_id, const std::uint8_t* data, std::uint8_t len);

// Sender side: writes `counter` (mod 15) into byte 1's low nibble, keeping its high nibble,
// then the CRC into byte 0. Returns false (and leaves data untouched) if len < 2 or data null.
[[nodiscard]] bool e2e_protect(std::uint16_t data_id, std::uint8_t counter, std::uint8_t* data, std::uint8_t len);

[[nodiscard]] constexpr std::uint8_t e2e_counter_of(const std::uint8_t* data) {
  return static_cast<std::uint8_t>(data[kE2eCounterByte] & 0x0FU);
}

// One sender per protected message: protect() stamps the next counter value.
class E2eSender {
 public:
  constexpr E2eSender() = default;
  explicit constexpr E2eSender(std::uint16_t data_id) : data_id_(data_id) {}
  [[nodiscard]] bool protect(std::uint8_t* data, std::uint8_t len);
  [[nodiscard]] constexpr std::uint8_t next_counter() const { return counter_; }
  [[nodiscard]] constexpr std::uint16_t data_id() const { return data_id_; }

 private:
  std::uint16_t data_id_ = 0;
  std::uint8_t counter_ = 0;
};

}  // namespace gw::fw
