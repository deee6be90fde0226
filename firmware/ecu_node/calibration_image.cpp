#include "firmware/ecu_node/calibration_image.hpp"

#include <cstring>

#include "firmware/traj_cache/crc32.hpp"

namespace gw::fw {

namespace {

constexpr std::uint8_t kMagic[4] = {'G', 'W', 'C', 'L'};

// A tripwire for visit_fields(): a member added to the calibration or the node options
// changes these sizes (the same on the x86-64 host and the Cortex-M7), and must be added to
// the field list below (and kCalibrationFormat raised) before this compiles again.
static_assert(sizeof(EcuCalibration) == 736, "EcuCalibration changed: update visit_fields() and kCalibrationFormat");
static_assert(sizeof(EcuNodeOptions) == (sizeof(void*) == 8 ? 80U : 72U), "EcuNodeOptions changed: update visit_fields() and kCalibrationFormat");

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (unsigned i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8U * i));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (unsigned i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8U * i);
  return v;
}

// Little-endian field writer into a bounded buffer; a write past the end sets `full`.
class Writer {
 public:
  Writer(std::uint8_t* out, std::size_t cap) : out_(out), cap_(cap) {}
  void bytes(const std::uint8_t* p, std::size_t n) {
    if (n > cap_ - pos_) {
      full_ = true;
      return;
    }
    std::memcpy(out_ + pos_, p, n);
    pos_ += n;
  }
  void u64(std::uint64_t v) {
    std::uint8_t b[8];
    for (unsigned i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(v >> (8U * i));
    bytes(b, 8);
  }
  void f64(double v) {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    u64(u);
  }
  void i32(int v) {
    std::uint8_t b[4];
    put_u32(b, static_cast<std::uint32_t>(v));
    bytes(b, 4);
  }
  void u8(std::uint8_t v) { bytes(&v, 1); }
  std::size_t size() const { return pos_; }
  bool full() const { return full_; }

 private:
  std::uint8_t* out_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool full_ = false;
};

class Reader {
 public:
  Reader(const std::uint8_t* in, std::size_t len) : in_(in), len_(len) {}
  void bytes(std::uint8_t* p, std::size_t n) {
    if (n > len_ - pos_) {
      short_ = true;
      std::memset(p, 0, n);
      return;
    }
    std::memcpy(p, in_ + pos_, n);
    pos_ += n;
  }
  std::uint64_t u64() {
    std::uint8_t b[8];
    bytes(b, 8);
    std::uint64_t v = 0;
    for (unsigned i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[i]) << (8U * i);
    return v;
  }
  double f64() {
    const std::uint64_t u = u64();
    double v = 0.0;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  int i32() {
    std::uint8_t b[4];
    bytes(b, 4);
    return static_cast<int>(get_u32(b));
  }
  std::uint8_t u8() {
    std::uint8_t v = 0;
    bytes(&v, 1);
    return v;
  }
  bool exhausted() const { return short_; }
  bool at_end() const { return pos_ == len_; }

 private:
  const std::uint8_t* in_;
  std::size_t len_;
  std::size_t pos_ = 0;
  bool short_ = false;
};

// One field list for both directions: Io is an encoder (values read from the image) or a
// decoder (values written into it). Enums and counts are range-checked by the decoder.
struct Encode {
  Writer& w;
  void f64(const double& v) { w.f64(v); }
  void i32(const int& v) { w.i32(v); }
  void flag(const bool& v) { w.u8(v ? 1 : 0); }
  template <class E>
  void enumeration(const E& v, std::uint8_t /*max*/) { w.u8(static_cast<std::uint8_t>(v)); }
  void key(const secoc::Key& k) { w.bytes(k.bytes, sizeof k.bytes); }
  void lights(const RouteLights& l) {
    w.u8(static_cast<std::uint8_t>(l.size()));
    for (std::size_t i = 0; i < l.size(); ++i) {
      w.f64(l[i].position_m);
      w.f64(l[i].green_s);
      w.f64(l[i].red_s);
      w.f64(l[i].offset_s);
    }
  }
};

struct Decode {
  Reader& r;
  bool bad = false;
  void f64(double& v) { v = r.f64(); }
  void i32(int& v) { v = r.i32(); }
  void flag(bool& v) {
    const std::uint8_t b = r.u8();
    if (b > 1) bad = true;
    v = b == 1;
  }
  template <class E>
  void enumeration(E& v, std::uint8_t max) {
    const std::uint8_t b = r.u8();
    if (b > max) bad = true;
    v = static_cast<E>(b);
  }
  void key(secoc::Key& k) { r.bytes(k.bytes, sizeof k.bytes); }
  void lights(RouteLights& l) {
    const std::uint8_t n = r.u8();
    l.clear();
    if (n > RouteLights::capacity()) {
      bad = true;
      return;
    }
    for (std::uint8_t i = 0; i < n; ++i) {
      gw::model::SignalTiming t{};
      t.position_m = r.f64();
      t.green_s = r.f64();
      t.red_s = r.f64();
      t.offset_s = r.f64();
      (void)l.push_back(t);
    }
  }
};

// Every persisted field, once. Img is CalibrationImage or const CalibrationImage.
template <class Io, class Img>
void visit_fields(Io& io, Img& img) {
  auto& c = img.cal;
  io.i32(c.node_index);
  auto& v = c.vehicle;
  io.enumeration(v.vehicle_class, 1);
  io.f64(v.mass_kg);
  io.f64(v.drag_coefficient);
  io.f64(v.frontal_area_m2);
  io.f64(v.rolling_coeff);
  io.f64(v.air_density);
  io.f64(v.gear_ratio);
  io.f64(v.wheel_radius_m);
  io.f64(v.driveline_eff);
  io.f64(v.accel_max_mps2);
  io.f64(v.accel_min_mps2);
  io.f64(v.length_m);
  io.f64(v.driveline_lag_s);
  io.f64(v.motor.copper_k_c);
  io.f64(v.motor.iron_k_i);
  io.f64(v.motor.windage_k_w);
  io.f64(v.motor.constant_c_w);
  io.f64(v.motor.torque_max_nm);
  io.f64(v.motor.speed_max_radps);
  io.f64(c.predecessor_length_m);
  io.f64(c.route_length_m);
  io.f64(c.ds_m);
  io.f64(c.speed_limit_mps);
  io.f64(c.grade_rad);
  io.f64(c.t_max_s);
  io.lights(c.lights);
  io.f64(c.weights.alpha);
  io.f64(c.weights.beta);
  io.f64(c.weights.gamma);
  io.f64(c.weights.red_penalty);
  io.f64(c.weights.v_des_mps);
  io.f64(c.velocity_step_mps);
  io.f64(c.green_margin_s);
  io.f64(c.departure_bucket_s);
  io.enumeration(c.recuperation, 1);
  io.f64(c.s0_m);
  auto& k = c.cacc;
  io.f64(k.gains.kp);
  io.f64(k.gains.kd);
  io.f64(k.gains.ka);
  io.f64(k.headway_s);
  io.f64(k.standstill_m);
  io.f64(k.length_m);
  io.f64(k.driveline_lag_s);
  io.f64(k.predecessor_lag_s);
  io.f64(k.accel_min_mps2);
  io.f64(k.accel_max_mps2);
  io.f64(k.period_s);
  io.f64(k.acc_headway_s);
  io.f64(k.beacon_hold_s);
  io.f64(k.beacon_timeout_s);
  io.f64(k.headway_rate_sps);
  io.f64(k.feedforward_ramp_s);
  auto& t = c.tracker;
  io.f64(t.k_v);
  io.f64(t.k_s);
  io.f64(t.max_schedule_accel);
  io.f64(t.accel_min_mps2);
  io.f64(t.accel_max_mps2);
  io.f64(c.condition2_min_avg_motor_eff);
  io.enumeration(c.leader_plan, 1);
  io.i32(c.platoon_size);
  auto& o = img.options;
  io.f64(o.beacon_nominal_latency_s);
  io.i32(o.beacon_every_ticks);
  io.flag(o.measured_fields_on_bus);
  io.flag(o.secoc.enabled);
  io.key(o.secoc.spat);
  io.key(o.secoc.own);
  io.key(o.secoc.predecessor);
  io.flag(o.secoc.has_predecessor);
  io.flag(o.plan_fd);
}

}  // namespace

const char* to_string(CalibrationError e) {
  switch (e) {
    case CalibrationError::none: return "none";
    case CalibrationError::too_short: return "shorter than its header says";
    case CalibrationError::bad_magic: return "no calibration (magic is not GWCL)";
    case CalibrationError::bad_version: return "calibration format version not supported";
    case CalibrationError::bad_crc: return "calibration CRC-32 mismatch";
    case CalibrationError::bad_length: return "payload length does not match the format's fields";
    case CalibrationError::bad_value: return "an enum, flag or count out of range";
    case CalibrationError::no_room: return "output buffer too small";
  }
  return "?";
}

std::size_t encode_calibration(const CalibrationImage& image, std::uint8_t* out, std::size_t cap,
                               CalibrationError& error) {
  error = CalibrationError::none;
  if (cap < kCalibrationHeaderBytes) {
    error = CalibrationError::no_room;
    return 0;
  }
  Writer w(out + kCalibrationHeaderBytes, cap - kCalibrationHeaderBytes);
  Encode enc{w};
  visit_fields(enc, image);
  if (w.full()) {
    error = CalibrationError::no_room;
    return 0;
  }
  const auto payload = static_cast<std::uint32_t>(w.size());
  std::memcpy(out, kMagic, sizeof kMagic);
  out[4] = static_cast<std::uint8_t>(kCalibrationFormat & 0xFFU);
  out[5] = static_cast<std::uint8_t>(kCalibrationFormat >> 8U);
  out[6] = 0;
  out[7] = 0;
  put_u32(out + 8, payload);
  put_u32(out + 12, crc32(out + kCalibrationHeaderBytes, payload));
  return kCalibrationHeaderBytes + payload;
}

bool decode_calibration(const std::uint8_t* in, std::size_t len, CalibrationImage& image, CalibrationError& error) {
  error = CalibrationError::none;
  if (len < kCalibrationHeaderBytes) {
    error = CalibrationError::too_short;
    return false;
  }
  if (std::memcmp(in, kMagic, sizeof kMagic) != 0) {
    error = CalibrationError::bad_magic;
    return false;
  }
  const auto version = static_cast<std::uint16_t>(in[4] | (in[5] << 8U));
  if (version != kCalibrationFormat) {
    error = CalibrationError::bad_version;
    return false;
  }
  const std::uint32_t payload = get_u32(in + 8);
  if (payload > len - kCalibrationHeaderBytes) {
    error = CalibrationError::too_short;
    return false;
  }
  if (crc32(in + kCalibrationHeaderBytes, payload) != get_u32(in + 12)) {
    error = CalibrationError::bad_crc;
    return false;
  }
  Reader r(in + kCalibrationHeaderBytes, payload);
  Decode dec{r};
  CalibrationImage out{};
  visit_fields(dec, out);
  if (r.exhausted() || !r.at_end()) {
    error = CalibrationError::bad_length;
    return false;
  }
  if (dec.bad) {
    error = CalibrationError::bad_value;
    return false;
  }
  image = out;
  return true;
}

}  // namespace gw::fw
