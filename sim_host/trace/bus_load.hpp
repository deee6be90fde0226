// Per-ID statistics and worst-case bus load of a trace. Bits per frame follow can-utils
// canbusload's worst case (bit stuffing included): 55 + 10·n for an 11-bit ID with n data
// bytes (docs/spec.md §3.4), 80 + 10·n for a 29-bit ID. CAN FD frames are counted with the same
// nominal-rate formula (an upper bound when BRS is set).
#pragma once

#include <cstdint>
#include <map>
#include <utility>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

constexpr std::uint32_t worst_case_bits(const hal::CanFrame& f) {
  const std::uint32_t n = f.rtr ? 0U : f.len;
  return (f.extended ? 80U : 55U) + 10U * n;
}

struct IdStats {
  std::uint64_t frames = 0;
  std::uint64_t bits = 0;
  std::uint64_t first_us = 0;
  std::uint64_t last_us = 0;
};

class BusLoad {
 public:
  void add(std::uint64_t timestamp_us, const hal::CanFrame& f);
  // Load over [first frame, last frame] at bitrate (bit/s); 0 for fewer than 2 frames.
  double load(double bitrate) const;
  double duration_s() const;
  std::uint64_t frames() const { return frames_; }
  // Key: (extended, id).
  const std::map<std::pair<bool, std::uint32_t>, IdStats>& per_id() const { return per_id_; }

 private:
  std::map<std::pair<bool, std::uint32_t>, IdStats> per_id_;
  std::uint64_t frames_ = 0;
  std::uint64_t bits_ = 0;
  std::uint64_t first_us_ = 0;
  std::uint64_t last_us_ = 0;
};

}  // namespace gw::sim::trace

namespace gw::sim::trace {

// Exact length in bits of a classic CAN frame on the wire, bit stuffing included (ISO
// 11898-1:2015 §10.4: SOF … CRC field stuffed after five equal bits; CRC-15 polynomial
// 0x4599; then CRC delimiter, ACK slot and delimiter, 7-bit EOF and 3-bit intermission).
// CAN FD frames return 0: their exact length needs the FD stuff-count and CRC-17/21 rules
// and the data-phase bit rate, which this function does not model.
std::uint32_t exact_bits(const hal::CanFrame& f);

}  // namespace gw::sim::trace
