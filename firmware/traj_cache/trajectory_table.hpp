// A finished DP plan as a lookup table over distance (docs/spec.md §3.1): per point s_k = s0 + k·ds
// the planned speed v*, arrival time t* and acceleration a* (of the step leaving s_k), in
// fixed point:
//   v: uint16, 0.001 m/s per LSB   (0 … 65.535 m/s)
//   t: uint32, 1 ms per LSB, absolute (0 … 49.7 days)
//   a: int16,  0.001 m/s² per LSB  (±32.767 m/s²)
//   s0: int32 mm, ds: uint16 mm
// The control task reads reference_at(position) every 10 ms; the same table is what a leader
// sends to its follower (ISO-TP), in the serialised form below.
//
// Serialised form, version 1, little-endian (20 + 6·n + 4 bytes; 2501 points → 15 030 bytes):
//   0  'G' 'W' 'T' 'T'   magic
//   4  u8  version (= kTableFormatVersion)
//   5  u8  status (PlanStatus of the plan the table came from)
//   6  u16 point count n (1 … kMaxSteps + 1)
//   8  i32 s0 [mm]
//  12  u16 ds [mm]
//  14  u16 reserved (0)
//  16  u32 t0 [ms]
//  20  n × { u16 v [mm/s], i16 a [mm/s²], u16 Δt [ms] = t_k − t_{k−1} (0 for k = 0) }
//  20+6n u32 CRC-32/ISO-HDLC over bytes [0, 20+6n)
// Times are sent as deltas of the quantised absolute times, so the receiver rebuilds t
// exactly; a step of more than 65.535 s cannot be sent (kValueOutOfRange).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"

namespace gw::fw {

inline constexpr std::uint8_t kTableFormatVersion = 1;
inline constexpr int kMaxTablePoints = kMaxSteps + 1;
inline constexpr std::size_t kTableHeaderBytes = 20;
inline constexpr std::size_t kTablePointBytes = 6;
inline constexpr std::size_t kTableCrcBytes = 4;
inline constexpr std::size_t serialized_table_size(int points) {
  return kTableHeaderBytes + kTablePointBytes * static_cast<std::size_t>(points) + kTableCrcBytes;
}
inline constexpr std::size_t kMaxSerializedTableBytes = serialized_table_size(kMaxTablePoints);

enum class TableError : std::uint8_t {
  ok = 0,
  buffer_too_small,   // serialize: cap too small; deserialize: shorter than its header says
  bad_magic,
  version_mismatch,
  bad_length,        // point count 0 / beyond capacity, or length ≠ the count's size
  crc_mismatch,
  value_out_of_range,  // a value does not fit its fixed-point field
  empty,
};

const char* to_string(TableError e);

struct Reference {
  bool valid = false;
  double v_mps = 0.0;
  double t_s = 0.0;
  double a_mps2 = 0.0;
};

class TrajectoryTable {
 public:
  // Quantises a profile of `points` points (v, t, a arrays of doubles, e.g. a PlanResult's).
  TableError assign(double s0_m, double ds_m, int points, const double* v_mps, const double* t_s,
                    const double* a_mps2, std::uint8_t status);
  void clear() { count_ = 0; }

  // v and t interpolate linearly between the two points around position_m; a is the
  // acceleration of the step containing position_m (the plan holds a constant over a step).
  // Positions before s0 / beyond the last point clamp to the first / last point.
  Reference reference_at(double position_m) const;

  TableError serialize(std::uint8_t* buf, std::size_t cap, std::size_t* written) const;
  TableError deserialize(const std::uint8_t* buf, std::size_t len);

  int count() const { return count_; }
  std::uint8_t status() const { return status_; }
  double s0_m() const { return s0_mm_ * 1e-3; }
  double ds_m() const { return ds_mm_ * 1e-3; }
  double v_at(int k) const { return v_[static_cast<std::size_t>(k)] * 1e-3; }
  double t_at(int k) const { return t_[static_cast<std::size_t>(k)] * 1e-3; }
  double a_at(int k) const { return a_[static_cast<std::size_t>(k)] * 1e-3; }
  bool operator==(const TrajectoryTable& o) const;

 private:
  int count_ = 0;
  std::uint8_t status_ = 0;
  std::int32_t s0_mm_ = 0;
  std::uint16_t ds_mm_ = 0;
  std::array<std::uint16_t, kMaxTablePoints> v_{};
  std::array<std::uint32_t, kMaxTablePoints> t_{};
  std::array<std::int16_t, kMaxTablePoints> a_{};
};

}  // namespace gw::fw
