// pcapng (IETF draft-ietf-opsawg-pcapng, the format Wireshark writes) with one Interface
// Description Block per CAN channel: LINKTYPE_CAN_SOCKETCAN (227), snaplen 72, if_name the
// channel's name, microsecond timestamps (the default if_tsresol). Each frame is an Enhanced
// Packet Block on its channel's interface, with the packet bytes of pcap_writer.hpp. An IDB is
// written when its channel first appears (the format allows IDBs anywhere before their first
// packet), so the writer streams: no pass over the input to find the channels first.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

class PcapngWriter {
 public:
  explicit PcapngWriter(const std::string& path);
  ~PcapngWriter();
  PcapngWriter(const PcapngWriter&) = delete;
  PcapngWriter& operator=(const PcapngWriter&) = delete;

  bool ok() const { return file_ != nullptr && !failed_; }
  const std::string& error() const { return error_; }
  bool write(std::uint64_t timestamp_us, std::string_view channel, const hal::CanFrame& f);
  // The channels in interface-ID order (IDB 0, 1, ...).
  const std::vector<std::string>& interfaces() const { return interfaces_; }
  bool close();

 private:
  std::uint32_t interface_of(std::string_view channel);
  void put(const void* p, std::size_t n);
  void put32(std::uint32_t v);
  void put16(std::uint16_t v);
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::string error_;
  std::vector<std::string> interfaces_;
  std::uint32_t last_ = 0;  // the interface of the previous frame: the usual case is the same channel again
};

}  // namespace gw::sim::trace
