// greenwave-trace export --pcap / --csv: the frames of one or more traces, merged into one
// timeline by timestamp (tools/trace/merged_input.hpp); error frames are not exported.
//   --pcap: classic pcap (LINKTYPE_CAN_SOCKETCAN) while the input holds one channel, byte for
//           byte what single-channel tools expect; pcapng with one interface per channel
//           (sim_host/trace/pcapng_writer.hpp) for several logs, a log of several channels, or
//           an output named *.pcapng.
//   --csv:  one row per frame with its channel.
#pragma once

#include <string>
#include <vector>

namespace gw::tools {

// 0 = every line parsed, 1 = lines were skipped, 2 = an input or the output failed.
int export_pcap(const std::vector<std::string>& logs, const std::string& path);
int export_csv(const std::vector<std::string>& logs, const std::string& path);

}  // namespace gw::tools
