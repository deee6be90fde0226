#include "firmware/traj_cache/trajectory_table.hpp"

#include <cmath>

#include "firmware/traj_cache/crc32.hpp"

namespace gw::fw {

namespace {
bool quantise(double x, double scale, double lo, double hi, double* out) {
  const double q = std::round(x * scale);
  if (!(q >= lo && q <= hi)) return false;  // also rejects NaN
  *out = q;
  return true;
}

void put16(std::uint8_t* p, std::uint16_t x) {
  p[0] = static_cast<std::uint8_t>(x & 0xFFU);
  p[1] = static_cast<std::uint8_t>(x >> 8U);
}
void put32(std::uint8_t* p, std::uint32_t x) {
  for (unsigned i = 0; i < 4U; ++i) p[i] = static_cast<std::uint8_t>((x >> (8U * i)) & 0xFFU);
}
std::uint16_t get16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8U)); }
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t x = 0;
  for (unsigned i = 0; i < 4U; ++i) x |= static_cast<std::uint32_t>(p[i]) << (8U * i);
  return x;
}
}  // namespace

const char* to_string(TableError e) {
  switch (e) {
    case TableError::ok: return "ok";
    case TableError::buffer_too_small: return "buffer too small";
    case TableError::bad_magic: return "bad magic";
    case TableError::version_mismatch: return "version mismatch";
    case TableError::bad_length: return "bad length";
    case TableError::crc_mismatch: return "CRC mismatch";
    case TableError::value_out_of_range: return "value out of range";
    case TableError::empty: return "empty table";
  }
  return "?";
}

TableError TrajectoryTable::assign(double s0_m, double ds_m, int points, const double* v_mps, const double* t_s,
                                   const double* a_mps2, std::uint8_t status) {
  count_ = 0;
  if (points < 1 || points > kMaxTablePoints) return TableError::bad_length;
  double q = 0.0;
  if (!quantise(s0_m, 1e3, -2147483648.0, 2147483647.0, &q)) return TableError::value_out_of_range;
  s0_mm_ = static_cast<std::int32_t>(q);
  if (!quantise(ds_m, 1e3, 1.0, 65535.0, &q)) return TableError::value_out_of_range;
  ds_mm_ = static_cast<std::uint16_t>(q);
  for (int k = 0; k < points; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!quantise(v_mps[i], 1e3, 0.0, 65535.0, &q)) return TableError::value_out_of_range;
    v_[i] = static_cast<std::uint16_t>(q);
    if (!quantise(t_s[i], 1e3, 0.0, 4294967295.0, &q)) return TableError::value_out_of_range;
    t_[i] = static_cast<std::uint32_t>(q);
    if (k > 0 && (t_[i] < t_[i - 1] || t_[i] - t_[i - 1] > 65535U)) return TableError::value_out_of_range;
    if (!quantise(a_mps2[i], 1e3, -32767.0, 32767.0, &q)) return TableError::value_out_of_range;
    a_[i] = static_cast<std::int16_t>(q);
  }
  status_ = status;
  count_ = points;
  return TableError::ok;
}

Reference TrajectoryTable::reference_at(double position_m) const {
  Reference r;
  if (count_ == 0) return r;
  r.valid = true;
  const double x = (position_m * 1e3 - s0_mm_) / ds_mm_;
  const int last = count_ - 1;
  if (!(x > 0.0) || last == 0) {
    r.v_mps = v_at(0);
    r.t_s = t_at(0);
    r.a_mps2 = a_at(0);
    return r;
  }
  if (x >= last) {
    r.v_mps = v_at(last);
    r.t_s = t_at(last);
    r.a_mps2 = a_at(last);
    return r;
  }
  const int k = static_cast<int>(x);
  const double f = x - k;
  r.v_mps = v_at(k) + f * (v_at(k + 1) - v_at(k));
  r.t_s = t_at(k) + f * (t_at(k + 1) - t_at(k));
  r.a_mps2 = a_at(k);
  return r;
}

TableError TrajectoryTable::serialize(std::uint8_t* buf, std::size_t cap, std::size_t* written) const {
  *written = 0;
  if (count_ == 0) return TableError::empty;
  const std::size_t size = serialized_table_size(count_);
  if (cap < size) return TableError::buffer_too_small;
  buf[0] = 'G';
  buf[1] = 'W';
  buf[2] = 'T';
  buf[3] = 'T';
  buf[4] = kTableFormatVersion;
  buf[5] = status_;
  put16(buf + 6, static_cast<std::uint16_t>(count_));
  put32(buf + 8, static_cast<std::uint32_t>(s0_mm_));
  put16(buf + 12, ds_mm_);
  put16(buf + 14, 0);
  put32(buf + 16, t_[0]);
  std::uint8_t* p = buf + kTableHeaderBytes;
  for (int k = 0; k < count_; ++k, p += kTablePointBytes) {
    const auto i = static_cast<std::size_t>(k);
    put16(p, v_[i]);
    put16(p + 2, static_cast<std::uint16_t>(a_[i]));
    put16(p + 4, static_cast<std::uint16_t>(k == 0 ? 0U : t_[i] - t_[i - 1]));
  }
  put32(p, crc32(buf, size - kTableCrcBytes));
  *written = size;
  return TableError::ok;
}

TableError TrajectoryTable::deserialize(const std::uint8_t* buf, std::size_t len) {
  count_ = 0;
  if (len < kTableHeaderBytes + kTableCrcBytes) return TableError::buffer_too_small;
  if (buf[0] != 'G' || buf[1] != 'W' || buf[2] != 'T' || buf[3] != 'T') return TableError::bad_magic;
  if (buf[4] != kTableFormatVersion) return TableError::version_mismatch;
  const int points = get16(buf + 6);
  if (points < 1 || points > kMaxTablePoints) return TableError::bad_length;
  const std::size_t size = serialized_table_size(points);
  if (len < size) return TableError::buffer_too_small;
  if (len != size) return TableError::bad_length;
  if (get32(buf + size - kTableCrcBytes) != crc32(buf, size - kTableCrcBytes)) return TableError::crc_mismatch;
  const std::uint16_t ds = get16(buf + 12);
  if (ds == 0) return TableError::value_out_of_range;
  // The format's fixed fields: reserved = 0, and the first point carries no time step (its
  // time is t0). Anything else is not a table this format writes, so it is refused rather
  // than read with a meaning the sender did not give it.
  if (get16(buf + 14) != 0 || get16(buf + kTableHeaderBytes + 4) != 0) return TableError::value_out_of_range;
  status_ = buf[5];
  s0_mm_ = static_cast<std::int32_t>(get32(buf + 8));
  ds_mm_ = ds;
  std::uint32_t t = get32(buf + 16);
  const std::uint8_t* p = buf + kTableHeaderBytes;
  for (int k = 0; k < points; ++k, p += kTablePointBytes) {
    const auto i = static_cast<std::size_t>(k);
    v_[i] = get16(p);
    a_[i] = static_cast<std::int16_t>(get16(p + 2));
    const std::uint32_t dt = get16(p + 4);
    if (t > UINT32_MAX - dt) return TableError::value_out_of_range;  // past the u32 ms range
    t += dt;
    t_[i] = t;
  }
  count_ = points;
  return TableError::ok;
}

bool TrajectoryTable::operator==(const TrajectoryTable& o) const {
  if (count_ != o.count_ || status_ != o.status_ || s0_mm_ != o.s0_mm_ || ds_mm_ != o.ds_mm_) return false;
  for (int k = 0; k < count_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (v_[i] != o.v_[i] || t_[i] != o.t_[i] || a_[i] != o.a_[i]) return false;
  }
  return true;
}

}  // namespace gw::fw
