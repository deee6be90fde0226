#include "tools/busload/busload.hpp"

#include <fmt/format.h>

#include <string_view>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::tools {

namespace {

// Messages whose DBC cycle is the control period follow the configured control period.
constexpr std::uint32_t kDbcControlCycleMs = dbc::VehicleState::kCycleTimeMs;

double rate_hz(const dbc::MessageInfo& m, const ChannelConfig& c) {
  const std::string_view name = m.name;
  const bool secoc_pdu = name.starts_with("SpatAuth") || name.starts_with("V2vAuth") || name == "SecOcDiag";
  if (secoc_pdu && !c.secoc) return 0.0;
  if (const int k = dbc::spat_auth_number(m.id); k >= 0) {
    return static_cast<unsigned>(k) < c.spat_lights ? c.spat_rate_hz : 0.0;
  }
  if (name.starts_with("V2vAuth")) {
    return c.v2v_rate_hz;
  }
  if (name.starts_with("SpatLight")) {
    const auto index = static_cast<unsigned>(m.id - dbc::SpatLight0::kId);
    return index < c.spat_lights ? c.spat_rate_hz : 0.0;
  }
  if (name.starts_with("V2vBeacon")) {
    return c.v2v_rate_hz;
  }
  if (m.is_iso_tp) {
    if (!c.iso_tp_transfer || c.iso_tp_stmin_ms <= 0.0) {
      return 0.0;  // event driven; stmin 0 would be unbounded, so it is not modelled
    }
    const double data_rate = 1000.0 / c.iso_tp_stmin_ms;
    const bool flow_control = name.ends_with("Fc");
    if (!flow_control) {
      return data_rate;
    }
    return c.iso_tp_block_size == 0 ? 0.0 : data_rate / c.iso_tp_block_size;
  }
  if (m.cycle_time_ms == kDbcControlCycleMs) {
    return 1000.0 / c.control_period_ms;
  }
  return m.cycle_time_ms == 0 ? 0.0 : 1000.0 / m.cycle_time_ms;
}

}  // namespace

ChannelLoad channel_load(const ChannelConfig& config) {
  ChannelLoad load;
  load.bitrate = config.bitrate;
  load.data_bitrate = config.data_bitrate;
  load.brs = config.brs;
  for (const dbc::MessageInfo& m : dbc::kMessages) {
    MessageLoad ml;
    ml.id = m.id;
    ml.name = m.name;
    ml.dlc = m.dlc;
    ml.rate_hz = rate_hz(m, config);
    // A CAN FD ISO-TP message carries the plan in CAN FD frames of its DLC only when the
    // transfer runs over CAN FD; a classic-CAN transfer uses 8-byte classic frames on it.
    ml.fd = m.is_fd && (!m.is_iso_tp || config.iso_tp_fd);
    ml.frame_len = ml.fd || m.dlc < 8U ? m.dlc : 8U;
    const bool extended = m.id > 0x7FFU;
    ml.frame_bits = ml.fd ? fd_frame_nominal_equivalent(worst_case_fd_frame_bits(ml.frame_len, extended, config.brs),
                                                        config.bitrate, config.data_bitrate)
                          : worst_case_frame_bits(ml.frame_len, extended);
    ml.bits_per_s = ml.rate_hz * ml.frame_bits;
    load.bits_per_s += ml.bits_per_s;
    load.messages.push_back(ml);
  }
  load.load_percent = 100.0 * load.bits_per_s / config.bitrate;
  return load;
}

std::string format_channel_load(const ChannelLoad& load) {
  std::string out = fmt::format("{:<6} {:<16} {:>3} {:<5} {:>8} {:>7} {:>10} {:>7}\n", "id", "message", "len", "frame",
                                "rate_Hz", "bits", "bit/s", "load_%");
  for (const MessageLoad& m : load.messages) {
    if (m.rate_hz <= 0.0) {
      continue;
    }
    out += fmt::format("0x{:03X}  {:<16} {:>3} {:<5} {:>8.1f} {:>7.1f} {:>10.0f} {:>7.3f}\n", m.id, m.name, m.frame_len,
                       m.fd ? "FD" : "CAN", m.rate_hz, m.frame_bits, m.bits_per_s, 100.0 * m.bits_per_s / load.bitrate);
  }
  out += fmt::format("total: {:.0f} bit/s of {} bit/s = {:.3f} % (worst case: classic 55 + 10*n bits/frame as canbusload; "
                     "CAN FD per include/linux/can/length.h, data phase at {} bit/s{})\n",
                     load.bits_per_s, load.bitrate, load.load_percent, load.data_bitrate, load.brs ? "" : " off (no BRS)");
  return out;
}

}  // namespace gw::tools
