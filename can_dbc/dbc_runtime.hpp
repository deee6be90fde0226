// Hand-written support for the generated DBC codecs (build/generated/can_dbc/greenwave_dbc.hpp):
// the status codes and the bit-level access for Intel (@1) and Motorola (@0) signals.
// Firmware-safe: header-only, no heap, no exceptions, constexpr where the language allows.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gw::dbc {

enum class Status : std::uint8_t {
  kOk = 0,
  kWrongDlc,     // payload length differs from the DBC's DLC
  kOutOfRange,   // a value lies outside [minimum, maximum] or is not in its value table
  kNullData,     // null data pointer
  kUnknownId,    // no message with this identifier in the DBC
  kBadCount,     // generic access: wrong number of values
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kWrongDlc: return "wrong_dlc";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kNullData: return "null_data";
    case Status::kUnknownId: return "unknown_id";
    case Status::kBadCount: return "bad_count";
  }
  return "?";
}

namespace detail {

// Bit b of the payload is bit (b % 8) of byte (b / 8): the DBC numbering of both byte orders.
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

// Intel: start is the LSB, bits ascend.
constexpr std::uint64_t extract_intel(const std::uint8_t* data, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned k = 0; k < length; ++k) {
    raw |= static_cast<std::uint64_t>(bit_at(data, start + k)) << k;
  }
  return raw;
}

// Motorola: start is the MSB.
constexpr std::uint64_t extract_motorola(const std::uint8_t* data, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  unsigned bit = start;
  for (unsigned k = 0; k < length; ++k) {
    raw = (raw << 1U) | bit_at(data, bit);
    bit = next_motorola_bit(bit);
  }
  return raw;
}

constexpr void insert_intel(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) {
  for (unsigned k = 0; k < length; ++k) {
    set_bit(data, start + k, static_cast<unsigned>((raw >> k) & 1U));
  }
}

constexpr void insert_motorola(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) {
  unsigned bit = start;
  for (unsigned k = 0; k < length; ++k) {
    set_bit(data, bit, static_cast<unsigned>((raw >> (length - 1U - k)) & 1U));
    bit = next_motorola_bit(bit);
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

// Physical -> raw by rounding to the nearest step (raw = round((phys - offset) / factor),
// Vector DBC scaling). NaN and values whose nearest raw lies outside [raw_min, raw_max] fail.
inline bool physical_to_raw(double phys, double factor, double offset, std::int64_t raw_min,
                            std::int64_t raw_max, std::int64_t& raw) {
  const double r = (phys - offset) / factor;
  if (!(r >= static_cast<double>(raw_min) - 0.5 && r <= static_cast<double>(raw_max) + 0.5)) {
    return false;
  }
  const std::int64_t rounded = std::llround(r);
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
