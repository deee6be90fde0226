// greenwave-trace stats: per channel and message, the frames, mean period and jitter
// against the DBC's GenMsgCycleTime, missing, late, early and duplicate frames (with the first
// timestamp of each), unknown IDs, and the bus load of each channel, worst case (canbusload's
// 55 + 10·n) and exact (bit stuffing of every frame counted); CAN FD frames in both with the
// worst case of tools/busload/frame_bits.hpp, their data phase at the data bit rate when BRS is
// set. The trace's timestamps are read as they are: simulated time for the host's lockstep
// logs, capture time for anyone else's.
#pragma once

#include <string>
#include <vector>


namespace gw::tools {

struct StatsOptions {
  double bitrate = 500000;
  // CAN FD data phase (frames with BRS); the DBC's GwDataBitrate unless given.
  double data_bitrate = 2000000;
  // A period longer than (1 + late_tolerance) × cycle makes the frame late; one of
  // (k + 0.5) × cycle or more counts k missing frames before it.
  double late_tolerance = 0.10;
  // A period below early_fraction × cycle makes the frame early: half a cycle, a frame of a
  // cyclic message must not come closer to its predecessor than to the slot after it.
  double early_fraction = 0.5;
  // An early frame is a duplicate instead when its payload (length, RTR bit, data bytes) equals
  // the previous frame's of that message on that channel and it follows within this window: the
  // same frame sent (or logged) twice, not re-sent on a faster schedule. 1 ms: a few frame
  // times (an 8-byte frame takes 0.27 ms at 500 kbit/s), far below the DBC's shortest cycle
  // (10 ms). An E2E-protected duplicate repeats its alive counter, which `e2e` reports as REPEATED.
  double duplicate_window_ms = 1.0;
  // Time window [from, to] in the trace's seconds (e.g. the run phase of a lockstep log,
  // after clock.json's release_offset_s); negative = open.
  double from_s = -1, to_s = -1;
};

// 0 = every line parsed, 1 = lines were skipped, 2 = the input could not be read.
int trace_stats(const std::vector<std::string>& paths, const StatsOptions& opt);

}  // namespace gw::tools
