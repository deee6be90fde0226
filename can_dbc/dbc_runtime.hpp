// Hand-written support for the generated DBC codecs (build/generated/can_dbc/greenwave_dbc.hpp):
// the status codes and the bit-level access for Intel (@1) and Motorola (@0) signals.
// Firmware-safe: header-only, no heap, no exceptions, constexpr where the language allows.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gw::dbc {

enum class Status : std::uint8_t {
  ok = 0,
  wrong_dlc,     // payload length differs from the DBC's DLC
  out_of_range,   // a value lies outside [minimum, maximum] or is not in its value table
  null_data,     // null data pointer
  unknown_id,    // no message with this identifier in the DBC
  bad_count,     // generic access: wrong number of values
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::wrong_dlc: return "wrong_dlc";
    case Status::out_of_range: return "out_of_range";
    case Status::null_data: return "null_data";
    case Status::unknown_id: return "unknown_id";
    case Status::bad_count: return "bad_count";
  }
  return "?";
}

namespace detail {

// The DBC's definition, bit by bit (tests/dbc/dbc_bit_runs_test.cpp checks the accessors
// below against it). Bit b of the payload is bit (b % 8) of byte (b / 8): the DBC numbering
// of both byte orders.
constexpr unsigned bit_at(const std::uint8_t* data, unsigned bit) {
  return (static_cast<unsigned>(data[bit / 8U]) >> (bit % 8U)) & 1U;
}

constexpr void set_bit(std::uint8_t* data, unsigned bit, unsigned value) {
  const auto mask = static_cast<std::uint8_t>(1U << (bit % 8U));
  data[bit / 8U] = value != 0U ? static_cast<std::uint8_t>(data[bit / 8U] | mask)
                               : static_cast<std::uint8_t>(data[bit / 8U] & static_cast<std::uint8_t>(~mask));
}

// Motorola (big-endian) walk in DBC "sawtooth" numbering: from the MSB downwards inside a
// byte, then on to bit 7 of the next byte (Vector DBC file format, signal byte order 0).
constexpr unsigned next_motorola_bit(unsigned bit) { return bit % 8U == 0U ? bit + 15U : bit - 1U; }

// The accessors below move a signal a byte-aligned run of bits at a time (at most 8 per
// step): the same bits as the DBC's bit-by-bit definition, in fewer steps.
// Mask of the low n bits (n = 0..8).
constexpr unsigned low_bits(unsigned n) { return (1U << n) - 1U; }

// Intel: start is the LSB, bits ascend (through bit 7 of a byte to bit 0 of the next).
constexpr std::uint64_t extract_intel(const std::uint8_t* data, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned k = 0; k < length;) {
    const unsigned bit = start + k;
    const unsigned off = bit % 8U;
    const unsigned take = 8U - off < length - k ? 8U - off : length - k;
    raw |= static_cast<std::uint64_t>((static_cast<unsigned>(data[bit / 8U]) >> off) & low_bits(take)) << k;
    k += take;
  }
  return raw;
}

// Motorola: start is the MSB; from it down to bit 0 of its byte, then from bit 7 of the next.
constexpr std::uint64_t extract_motorola(const std::uint8_t* data, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  unsigned bit = start;
  for (unsigned k = 0; k < length;) {
    const unsigned off = bit % 8U;
    const unsigned take = off + 1U < length - k ? off + 1U : length - k;
    const unsigned chunk = (static_cast<unsigned>(data[bit / 8U]) >> (off + 1U - take)) & low_bits(take);
    raw = (raw << take) | chunk;
    k += take;
    bit = (bit / 8U + 1U) * 8U + 7U;
  }
  return raw;
}

constexpr void insert_intel(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) {
  for (unsigned k = 0; k < length;) {
    const unsigned bit = start + k;
    const unsigned off = bit % 8U;
    const unsigned take = 8U - off < length - k ? 8U - off : length - k;
    const unsigned mask = low_bits(take) << off;
    const auto value = static_cast<unsigned>((raw >> k) & low_bits(take)) << off;
    data[bit / 8U] = static_cast<std::uint8_t>((static_cast<unsigned>(data[bit / 8U]) & ~mask) | value);
    k += take;
  }
}

constexpr void insert_motorola(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) {
  unsigned bit = start;
  for (unsigned k = 0; k < length;) {
    const unsigned off = bit % 8U;
    const unsigned take = off + 1U < length - k ? off + 1U : length - k;
    const unsigned shift = off + 1U - take;
    const unsigned mask = low_bits(take) << shift;
    const auto value = static_cast<unsigned>((raw >> (length - k - take)) & low_bits(take)) << shift;
    data[bit / 8U] = static_cast<std::uint8_t>((static_cast<unsigned>(data[bit / 8U]) & ~mask) | value);
    k += take;
    bit = (bit / 8U + 1U) * 8U + 7U;
  }
}

// Two's complement of a length-bit field (length 1..32).
constexpr std::int64_t sign_extend(std::uint64_t raw, unsigned length) {
  const std::uint64_t sign = std::uint64_t{1} << (length - 1U);
  return (raw & sign) != 0U ? static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(sign << 1U)
                            : static_cast<std::int64_t>(raw);
}

constexpr std::uint64_t to_field(std::int64_t raw, unsigned length) {
  return static_cast<std::uint64_t>(raw) & ((std::uint64_t{1} << length) - 1U);
}

// std::llround (nearest, halves away from zero) without the library call where the fraction
// can exist: the truncation and r minus it are exact in binary64 for |r| < 2^52, and from
// 2^52 on every double is an integer, which llround returns as it is.
inline std::int64_t round_half_away(double r) {
  if (!(std::fabs(r) < 4503599627370496.0)) return std::llround(r);  // 2^52 (or NaN)
  const auto t = static_cast<std::int64_t>(r);
  const double frac = r - static_cast<double>(t);
  return t + (frac >= 0.5 ? 1 : (frac <= -0.5 ? -1 : 0));
}

// Physical -> raw by rounding to the nearest step (raw = round((phys - offset) / factor),
// Vector DBC scaling). NaN and values whose nearest raw lies outside [raw_min, raw_max] fail.
inline bool physical_to_raw(double phys, double factor, double offset, std::int64_t raw_min,
                            std::int64_t raw_max, std::int64_t& raw) {
  const double r = (phys - offset) / factor;
  if (!(r >= static_cast<double>(raw_min) - 0.5 && r <= static_cast<double>(raw_max) + 0.5)) {
    return false;
  }
  const std::int64_t rounded = round_half_away(r);
  if (rounded < raw_min || rounded > raw_max) {
    return false;
  }
  raw = rounded;
  return true;
}

constexpr double raw_to_physical(std::int64_t raw, double factor, double offset) {
  return static_cast<double>(raw) * factor + offset;
}

}  // namespace detail
}  // namespace gw::dbc
