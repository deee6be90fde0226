// The calibration segment of an ECU image: what a real ECU has flashed beside its code — its
// EcuCalibration and the node options fixed at build time (beacon rate, SecOC keys, plan
// transport). The host writes it (sim_host/target/calibration_writer), the target reads it
// from its calibration flash region (hal/board/mps2_an500, docs/target.md). The layout is
// defined here, field by field, not by a struct's memory image, so a 64-bit host and a
// 32-bit MCU agree on it:
//
//   offset 0   magic "GWCL"
//          4   format version (u16, kCalibrationFormat), reserved u16 = 0
//          8   payload length [bytes] (u32)
//         12   CRC-32 (IEEE 802.3, firmware/traj_cache/crc32.hpp) of the payload (u32)
//         16   payload: every field in the order of visit_fields(), little endian;
//              doubles as IEEE 754 binary64, int as i32, bool and enums as u8, keys as
//              16 bytes, a light list as its count (u8) then each light.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/app/ecu_calibration.hpp"
#include "firmware/ecu_node/ecu_node.hpp"

namespace gw::fw {

inline constexpr std::uint16_t kCalibrationFormat = 1;
inline constexpr std::size_t kCalibrationHeaderBytes = 16;
// The calibration flash region's size (hal/board/mps2_an500/mps2_an500.ld CALIB).
inline constexpr std::size_t kCalibrationMaxBytes = 4096;

// What the image is flashed with: the calibration and the build-time node options (the
// platform's own, EcuNodeOptions::stacks, stay the platform's).
struct CalibrationImage {
  EcuCalibration cal{};
  EcuNodeOptions options{};
};

enum class CalibrationError : std::uint8_t {
  none,
  too_short,     // fewer bytes than the header, or than the header's payload length
  bad_magic,     // not "GWCL": no calibration flashed (erased flash reads as 0xFF / 0x00)
  bad_version,   // another format version
  bad_crc,       // the payload's CRC-32 does not match
  bad_length,    // the payload is longer or shorter than this format's fields
  bad_value,     // an enum or count out of range
  no_room,       // encode: the output buffer is too small
};
const char* to_string(CalibrationError e);

// Writes the image into out (at most cap bytes); returns the bytes written, 0 on error.
std::size_t encode_calibration(const CalibrationImage& image, std::uint8_t* out, std::size_t cap,
                               CalibrationError& error);
// Reads an image written by encode_calibration; false (and error set) when it is not one.
bool decode_calibration(const std::uint8_t* in, std::size_t len, CalibrationImage& image, CalibrationError& error);

}  // namespace gw::fw
