// Worst-case load of one greenwave vehicle channel, computed from the generated DBC table
// (IDs, DLCs, VFrameFormat, GenMsgCycleTime, bit rates) and the configured rates (docs/spec.md §3.4: each channel < 50 % at
// 500 kbit/s).
//
// Frame lengths: tools/busload/frame_bits.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "tools/busload/frame_bits.hpp"

namespace gw::tools {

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
  // The plan transfer over CAN FD (the DBC's CAN FD ISO-TP messages in frames of their DLC,
  // flow control as 8-byte CAN FD frames) instead of 8-byte classic frames.
  bool iso_tp_fd = false;
  // Nominal (arbitration) and CAN FD data bit rates: the DBC's Baudrate and GwDataBitrate
  // unless configured; brs: CAN FD frames switch to the data rate.
  std::uint32_t bitrate = dbc::kBitrate;
  std::uint32_t data_bitrate = dbc::kDataBitrate;
  bool brs = true;
  // SecOC cryptographic PDUs (docs/secoc.md): one SpatAuthK per SpatLightK, one V2vAuthTx/Rx
  // per beacon, SecOcDiag. Off: the unauthenticated channel.
  bool secoc = true;
};

struct MessageLoad {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  bool fd = false;          // counted as CAN FD frames on this channel
  unsigned frame_len = 0;   // data bytes of the frames counted
  double rate_hz = 0.0;
  double frame_bits = 0.0;  // nominal bit times per frame (CAN FD with BRS: data bits scaled)
  double bits_per_s = 0.0;
};

struct ChannelLoad {
  std::vector<MessageLoad> messages;  // every DBC message, rate 0 if absent from the channel
  double bits_per_s = 0.0;
  double load_percent = 0.0;
  std::uint32_t bitrate = 0;       // nominal bit/s: the load is bus time at this rate
  std::uint32_t data_bitrate = 0;  // CAN FD data phase
  bool brs = true;
};

[[nodiscard]] ChannelLoad channel_load(const ChannelConfig& config);
[[nodiscard]] std::string format_channel_load(const ChannelLoad& load);

}  // namespace gw::tools
