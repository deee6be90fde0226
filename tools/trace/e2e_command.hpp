// greenwave-trace e2e: audits every E2E-protected message of a trace (CRC, alive counter,
// data ID) with the firmware's own E2eReceiver (firmware/e2e), one receiver per channel and
// message configured from the DBC (GwE2eDataId, GwE2eMaxDeltaCounter, timeout). Every
// repeat, gap (lost frames, wrong sequence, timeout) and CRC error is listed with its
// timestamp.
#pragma once

#include <string>
#include <vector>

namespace gw::tools {

// 0 = no fault, 1 = at least one fault (or skipped lines), 2 = the input could not be read.
int trace_e2e(const std::vector<std::string>& paths, bool quiet);

}  // namespace gw::tools
