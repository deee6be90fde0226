// The byte-run signal accessors of can_dbc/dbc_runtime.hpp against the DBC's bit-by-bit
// definition (bit_at / set_bit / next_motorola_bit), for every start bit and length that fit
// a 64-byte CAN FD payload, on seeded pseudo-random payloads and raw values.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cmath>
#include <random>

#include "can_dbc/dbc_runtime.hpp"

namespace gw::dbc::detail {
namespace {

constexpr unsigned kBits = 64U * 8U;
using Payload = std::array<std::uint8_t, 64>;

std::uint64_t ref_extract_intel(const std::uint8_t* d, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned k = 0; k < length; ++k) raw |= static_cast<std::uint64_t>(bit_at(d, start + k)) << k;
  return raw;
}
std::uint64_t ref_extract_motorola(const std::uint8_t* d, unsigned start, unsigned length) {
  std::uint64_t raw = 0;
  unsigned bit = start;
  for (unsigned k = 0; k < length; ++k) {
    raw = (raw << 1U) | bit_at(d, bit);
    bit = next_motorola_bit(bit);
  }
  return raw;
}
void ref_insert_intel(std::uint8_t* d, unsigned start, unsigned length, std::uint64_t raw) {
  for (unsigned k = 0; k < length; ++k) set_bit(d, start + k, static_cast<unsigned>((raw >> k) & 1U));
}
void ref_insert_motorola(std::uint8_t* d, unsigned start, unsigned length, std::uint64_t raw) {
  unsigned bit = start;
  for (unsigned k = 0; k < length; ++k) {
    set_bit(d, bit, static_cast<unsigned>((raw >> (length - 1U - k)) & 1U));
    bit = next_motorola_bit(bit);
  }
}
// The last bit a Motorola signal of `length` bits from `start` touches fits the payload.
bool motorola_fits(unsigned start, unsigned length) {
  unsigned bit = start;
  for (unsigned k = 1; k < length; ++k) {
    bit = next_motorola_bit(bit);
    if (bit >= kBits) return false;
  }
  return true;
}

Payload random_payload(std::mt19937_64& rng) {
  Payload p{};
  for (auto& b : p) b = static_cast<std::uint8_t>(rng());
  return p;
}

TEST(DbcBitRuns, IntelEqualsBitByBitDefinition) {
  std::mt19937_64 rng(7);
  for (unsigned length = 1; length <= 64; ++length) {
    for (unsigned start = 0; start + length <= kBits; start += (start < 80 ? 1U : 37U)) {
      const Payload d = random_payload(rng);
      ASSERT_EQ(extract_intel(d.data(), start, length), ref_extract_intel(d.data(), start, length))
          << "start " << start << " length " << length;
      const std::uint64_t raw = rng() >> (64U - length);
      Payload a = d, b = d;
      insert_intel(a.data(), start, length, raw);
      ref_insert_intel(b.data(), start, length, raw);
      ASSERT_EQ(a, b) << "start " << start << " length " << length;
    }
  }
}

TEST(DbcBitRuns, MotorolaEqualsBitByBitDefinition) {
  std::mt19937_64 rng(11);
  for (unsigned length = 1; length <= 64; ++length) {
    for (unsigned start = 0; start < kBits; start += (start < 80 ? 1U : 37U)) {
      if (!motorola_fits(start, length)) continue;
      const Payload d = random_payload(rng);
      ASSERT_EQ(extract_motorola(d.data(), start, length), ref_extract_motorola(d.data(), start, length))
          << "start " << start << " length " << length;
      const std::uint64_t raw = rng() >> (64U - length);
      Payload a = d, b = d;
      insert_motorola(a.data(), start, length, raw);
      ref_insert_motorola(b.data(), start, length, raw);
      ASSERT_EQ(a, b) << "start " << start << " length " << length;
    }
  }
}

TEST(DbcBitRuns, AccessorsAreConstexpr) {
  constexpr std::array<std::uint8_t, 8> d{0x00, 0x00, 0xD2, 0xF4, 0x7F, 0xE0, 0xB1, 0xFF};
  static_assert(extract_intel(d.data(), 16, 12) == 0x4D2);
  static_assert(extract_motorola(d.data(), 36, 13) == 0x1FE0);  // byte 4 bits 4..0, then byte 5
  SUCCEED();
}

}  // namespace
}  // namespace gw::dbc::detail

namespace gw::dbc::detail {
namespace {

// round_half_away is std::llround: halves, the doubles next to them, both signs, large values.
TEST(DbcRounding, RoundHalfAwayEqualsLlround) {
  const double cases[] = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                          1234.5, -1234.5, 4503599627370495.5, -4503599627370495.5, 4503599627370496.0,
                          9007199254740993.0, -9007199254740993.0, 1e18, -1e18};
  for (const double r : cases) {
    EXPECT_EQ(round_half_away(r), std::llround(r)) << r;
    EXPECT_EQ(round_half_away(std::nextafter(r, 1e300)), std::llround(std::nextafter(r, 1e300))) << r;
    EXPECT_EQ(round_half_away(std::nextafter(r, -1e300)), std::llround(std::nextafter(r, -1e300))) << r;
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0e6, 2.0e6);
  for (int i = 0; i < 200000; ++i) {
    const double r = i % 2 == 0 ? u(rng) : std::round(u(rng)) + 0.5 * ((i / 2) % 2 == 0 ? 1 : -1);
    ASSERT_EQ(round_half_away(r), std::llround(r)) << r;
  }
}

}  // namespace
}  // namespace gw::dbc::detail
