// A CanPort that records what is sent (and can refuse sends), for byte-level tests.
#pragma once

#include <string>
#include <vector>

#include "hal/can_port.hpp"

namespace gw::fw::isotp::test {

class RecordingPort final : public hal::CanPort {
 public:
  hal::Status send(const hal::CanFrame& f) override {
    if (refuse) return hal::Status::tx_buffer_full;
    sent.push_back(f);
    return hal::Status::ok;
  }
  hal::Status receive(hal::CanFrame&, std::uint64_t) override { return hal::Status::timeout; }
  hal::CanErrorState error_state() const override { return {}; }

  bool refuse = false;
  std::vector<hal::CanFrame> sent;
};

// "10 14 00 01" style dump of data[0..len).
inline std::string hex(const hal::CanFrame& f) {
  static const char* digits = "0123456789ABCDEF";
  std::string s;
  for (int i = 0; i < f.len; ++i) {
    if (i) s += ' ';
    s += digits[f.data[i] >> 4];
    s += digits[f.data[i] & 0xF];
  }
  return s;
}

inline hal::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

}  // namespace gw::fw::isotp::test
