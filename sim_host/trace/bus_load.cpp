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
