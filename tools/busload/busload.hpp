// Worst-case load of one greenwave vehicle channel, computed from the generated DBC table
// (IDs, DLCs, GenMsgCycleTime) and the configured rates (docs/spec.md §3.4: each channel < 50 % at
// 500 kbit/s).
//
// Frame length: can-utils canbusload (canframelen.c, mode CFL_WORSTCASE, the default of
// canbusload) counts a classic frame with n data bytes as 55 + 10·n bits for an 11-bit ID and
// 80 + 10·n for a 29-bit ID: the unstuffed frame (47 + 8·n bits for SFF, 67 + 8·n for EFF,
// including the 3-bit interframe space) plus a worst-case allowance for stuff bits.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gw::tools {

constexpr unsigned worst_case_frame_bits(unsigned data_bytes, bool extended_id) {
  return (extended_id ? 80U : 55U) + 10U * data_bytes;
}

struct ChannelConfig {
  double control_period_ms = 10.0;  // docs/spec.md §2: 10 ms control task; scales the 10 ms messages
  unsigned spat_lights = 2;         // paper section 4: two lights
  double spat_rate_hz = 10.0;       // docs/spec.md §2: 10 Hz per light
  double v2v_rate_hz = 10.0;        // docs/spec.md §2: 10 Hz DSRC beacons (configurable up to 100 Hz)
  // A plan transfer in progress in BOTH directions at once (predecessor -> this ECU and this
  // ECU -> successor): consecutive frames every STmin, one flow control per block.
  bool iso_tp_transfer = false;
  double iso_tp_stmin_ms = 5.0;
  unsigned iso_tp_block_size = 8;
  std::uint32_t bitrate = 500000;
  // SecOC cryptographic PDUs (docs/secoc.md): one SpatAuthK per SpatLightK, one V2vAuthTx/Rx
  // per beacon, SecOcDiag. Off: the unauthenticated channel.
  bool secoc = true;
};

struct MessageLoad {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  double rate_hz = 0.0;
  unsigned frame_bits = 0;
  double bits_per_s = 0.0;
};

struct ChannelLoad {
  std::vector<MessageLoad> messages;  // every DBC message, rate 0 if absent from the channel
  double bits_per_s = 0.0;
  double load_percent = 0.0;
  std::uint32_t bitrate = 0;
};

[[nodiscard]] ChannelLoad channel_load(const ChannelConfig& config);
[[nodiscard]] std::string format_channel_load(const ChannelLoad& load);

}  // namespace gw::tools
