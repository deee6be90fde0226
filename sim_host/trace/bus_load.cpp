#include "sim_host/trace/bus_load.hpp"

namespace gw::sim::trace {

void BusLoad::add(std::uint64_t timestamp_us, const hal::CanFrame& f) {
  const std::uint32_t bits = worst_case_bits(f);
  IdStats& s = per_id_[{f.extended, f.id}];
  if (s.frames == 0) s.first_us = timestamp_us;
  s.last_us = timestamp_us;
  ++s.frames;
  s.bits += bits;
  if (frames_ == 0) first_us_ = timestamp_us;
  last_us_ = timestamp_us;
  ++frames_;
  bits_ += bits;
}

double BusLoad::duration_s() const {
  return last_us_ > first_us_ ? static_cast<double>(last_us_ - first_us_) * 1e-6 : 0.0;
}

double BusLoad::load(double bitrate) const {
  const double d = duration_s();
  return d > 0.0 && bitrate > 0.0 ? static_cast<double>(bits_) / (d * bitrate) : 0.0;
}

}  // namespace gw::sim::trace

namespace gw::sim::trace {

std::uint32_t exact_bits(const hal::CanFrame& f) {
  if (f.fd) return 0;
  // The unstuffed bit sequence from SOF to the last data bit.
  std::uint8_t bits[160];
  std::size_t n = 0;
  auto put = [&](std::uint32_t v, int width) {
    for (int i = width - 1; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>((v >> i) & 1U);
  };
  put(0, 1);  // SOF (dominant)
  const std::uint32_t rtr = f.rtr ? 1U : 0U;
  if (f.extended) {
    put(f.id >> 18, 11);
    put(1, 1);  // SRR (recessive)
    put(1, 1);  // IDE
    put(f.id & 0x3FFFFU, 18);
    put(rtr, 1);
    put(0, 2);  // r1, r0
  } else {
    put(f.id, 11);
    put(rtr, 1);
    put(0, 1);  // IDE
    put(0, 1);  // r0
  }
  put(f.len, 4);
  if (!f.rtr)
    for (std::uint8_t i = 0; i < f.len; ++i) put(f.data[i], 8);
  // CRC-15/CAN over those bits.
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t next = bits[i] ^ ((crc >> 14) & 1U);
    crc = (crc << 1) & 0x7FFFU;
    if (next != 0) crc ^= 0x4599U;
  }
  put(crc, 15);
  // Stuff bits: after five equal bits, one complementary bit, which counts for the next run.
  std::uint32_t stuffed = 0;
  int run = 1;
  std::uint8_t last = bits[0];
  for (std::size_t i = 1; i < n; ++i) {
    if (bits[i] == last) {
      if (++run == 5) {
        ++stuffed;
        last = static_cast<std::uint8_t>(!last);  // the stuff bit
        run = 1;
      }
    } else {
      last = bits[i];
      run = 1;
    }
  }
  return static_cast<std::uint32_t>(n) + stuffed + 1 + 2 + 7 + 3;
}

}  // namespace gw::sim::trace
