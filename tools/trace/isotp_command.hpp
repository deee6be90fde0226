// greenwave-trace isotp: reassembles the ISO-TP transfers of a trace (ISO 15765-2, normal
// addressing, classic CAN; every DBC message marked GwIsoTp, its flow control being the
// message of the same name + "Fc"), both directions, and lists each: channel, direction,
// start and end time, bytes, consecutive and flow-control frames, BS/STmin and the
// smallest CF gap, and how it ended (complete, aborted by a new FF, sequence error,
// overflow, truncated by the end of the trace). A payload that starts with the trajectory
// table magic "GWTT" has its header decoded (firmware/traj_cache/trajectory_table.hpp):
// version, status, points, s0, ds, t0, and whether its length and CRC-32 check.
#pragma once

#include <string>
#include <vector>

namespace gw::tools {

// 0 = every transfer complete and every table intact, 1 otherwise, 2 = input unreadable.
int trace_isotp(const std::vector<std::string>& paths);

}  // namespace gw::tools
