// greenwave-trace monitor: a live terminal view of one or more greenwave buses (any URI:
// ubus:, socketcan:, inproc:), in the manner of cantools monitor: one line per channel and
// message with its latest decoded signals (VAL_ names), its rate over the last refresh
// interval, and its E2E state from the firmware's receiver (status of the latest frame and
// the faults counted so far). Redrawn every --refresh-ms with ANSI escapes; Ctrl-C ends it.
#pragma once

#include <string>
#include <vector>

namespace gw::tools {

struct MonitorOptions {
  std::vector<std::string> uris;
  double seconds = 0;      // 0 = until SIGINT/SIGTERM
  int refresh_ms = 250;
};

int monitor_buses(const MonitorOptions& opt);

}  // namespace gw::tools
