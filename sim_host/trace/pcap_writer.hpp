// pcap (libpcap classic format, microsecond timestamps) with LINKTYPE_CAN_SOCKETCAN (227),
// https://www.tcpdump.org/linktypes/LINKTYPE_CAN_SOCKETCAN.html: each packet is a 4-byte
// big-endian CAN ID with EFF (0x80000000) / RTR (0x40000000) / ERR (0x20000000) flags, a
// payload length byte, an FD flags byte (FDF 0x04 | BRS 0x01 | ESI 0x02 for FD), 2 reserved
// bytes, then the data padded to 8 (classic, 16 bytes as struct can_frame) or 64 (FD, 72
// bytes as struct canfd_frame) — the same bytes a SocketCAN capture holds.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

inline constexpr std::uint32_t kLinktypeCanSocketcan = 227;

// The packet bytes for one frame (exposed for tests and other writers).
std::vector<std::uint8_t> socketcan_packet(const hal::CanFrame& f);

class PcapWriter {
 public:
  explicit PcapWriter(const std::string& path);
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;

  bool ok() const { return file_ != nullptr; }
  const std::string& error() const { return error_; }
  bool write(std::uint64_t timestamp_us, const hal::CanFrame& f);
  bool close();

 private:
  std::FILE* file_ = nullptr;
  std::string error_;
};

}  // namespace gw::sim::trace
