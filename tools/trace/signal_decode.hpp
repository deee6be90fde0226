// Raw signal extraction with the generated DBC tables (kMessages / SignalInfo), the same
// checks as the generated codecs (DLC, raw range, value table), and the printing of a
// physical value. A signal whose factor and offset are exact decimals (factor 0.01 → 2
// digits) prints from integer arithmetic: raw × factor + offset without binary rounding.
// tests/trace check the result against the generated unpack_physical() frame by frame.
#pragma once

#include <cstdint>
#include <string_view>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/can_frame.hpp"
#include "tools/trace/out_buffer.hpp"

namespace gw::tools {

struct SignalFormat {
  int decimals = -1;          // ≥ 0: value = scaled / 10^decimals exactly; -1: print as %.10g
  std::int64_t mul = 1;       // factor × 10^decimals
  std::int64_t add = 0;       // offset × 10^decimals
};

// Per-signal format, computed once from the DBC (at most 9 decimals).
SignalFormat signal_format(const gw::dbc::SignalInfo& s);

inline std::int64_t extract_raw(const gw::dbc::SignalInfo& s, const std::uint8_t* data, std::uint64_t le64) {
  std::uint64_t raw;
  if (!s.big_endian && s.start_bit + s.length <= 64) {
    raw = le64 >> s.start_bit;
    if (s.length < 64) raw &= (std::uint64_t{1} << s.length) - 1;
  } else if (s.big_endian) {
    raw = gw::dbc::detail::extract_motorola(data, s.start_bit, s.length);
  } else {
    raw = gw::dbc::detail::extract_intel(data, s.start_bit, s.length);
  }
  return s.is_signed ? gw::dbc::detail::sign_extend(raw, s.length) : static_cast<std::int64_t>(raw);
}

inline std::uint64_t load_le64(const hal::CanFrame& f) {
  std::uint64_t v = 0;
  const std::uint8_t n = f.len < 8 ? f.len : 8;
  for (std::uint8_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(f.data[i]) << (8 * i);
  return v;
}

// VAL_ name of a raw value, or nullptr.
inline const char* value_name(const gw::dbc::SignalInfo& s, std::int64_t raw) {
  for (std::size_t i = 0; i < s.value_count; ++i)
    if (s.values[i].raw == raw) return s.values[i].name;
  return nullptr;
}

// The generated codecs' verdict on a frame of message `m`: kOk, kWrongDlc or kOutOfRange
// (a raw value outside [raw_min, raw_max] or not in its value table).
inline gw::dbc::Status check_frame(const gw::dbc::MessageInfo& m, const hal::CanFrame& f, std::int64_t* raws) {
  // ISO-TP on a CAN FD message: padded frames of 8 up to its DLC (classic or CAN FD plan
  // transfer); the signals lie in the first 8 bytes. Every other message: exactly its DLC.
  const bool len_ok = m.is_iso_tp && m.is_fd ? f.len >= 8 && f.len <= m.dlc : f.len == m.dlc;
  if (!len_ok) return gw::dbc::Status::wrong_dlc;
  const std::uint64_t le = load_le64(f);
  gw::dbc::Status st = gw::dbc::Status::ok;
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    const auto& s = m.signals[i];
    raws[i] = extract_raw(s, f.data, le);
    if (raws[i] < s.raw_min || raws[i] > s.raw_max) st = gw::dbc::Status::out_of_range;
    else if (s.has_value_table && value_name(s, raws[i]) == nullptr) st = gw::dbc::Status::out_of_range;
  }
  return st;
}

inline double physical(const gw::dbc::SignalInfo& s, std::int64_t raw) {
  return gw::dbc::detail::raw_to_physical(raw, s.factor, s.offset);
}

inline void put_value(OutBuffer& out, const gw::dbc::SignalInfo& s, const SignalFormat& fmt, std::int64_t raw) {
  if (fmt.decimals < 0) {
    out.put_double(physical(s, raw));
    return;
  }
  std::int64_t v = raw * fmt.mul + fmt.add;
  if (fmt.decimals == 0) {
    out.put_int(v);
    return;
  }
  if (v < 0) {
    out.put('-');
    v = -v;
  }
  std::int64_t p = 1;
  for (int i = 0; i < fmt.decimals; ++i) p *= 10;
  out.put_int(v / p);
  std::int64_t frac = v % p;
  if (frac == 0) return;  // 12.00 prints as 12, as %g would
  char digits[12];
  int n = fmt.decimals;
  for (int i = n - 1; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  while (n > 0 && digits[n - 1] == '0') --n;
  out.put('.');
  out.put(std::string_view(digits, static_cast<std::size_t>(n)));
}

}  // namespace gw::tools
