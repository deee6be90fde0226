// libFuzzer target: the candump log-line parser (sim_host/trace/candump_format). Any line is
// either refused with a non-empty message or gives a valid frame whose canonical line parses
// back to the same record.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "hal/can_status.hpp"
#include "sim_host/trace/candump_format.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  sim::trace::CandumpRecord rec;
  std::string error;
  if (!sim::trace::parse_candump_line(line, rec, error)) {
    if (error.empty()) fuzz::fail("a refused line without a message");
    return 0;
  }
  if (hal::validate_frame(rec.frame) != hal::FrameError::none) fuzz::fail("parsed an invalid frame");
  const std::string again = sim::trace::format_candump_line(rec.timestamp_us, rec.iface, rec.frame);
  sim::trace::CandumpRecord rec2;
  if (!sim::trace::parse_candump_line(again, rec2, error)) fuzz::fail("the canonical line does not parse");
  const auto& a = rec.frame;
  const auto& b = rec2.frame;
  if (rec.timestamp_us != rec2.timestamp_us || rec.iface != rec2.iface || a.id != b.id || a.len != b.len ||
      a.extended != b.extended || a.rtr != b.rtr || a.fd != b.fd || a.fd_flags != b.fd_flags ||
      std::memcmp(a.data, b.data, a.len) != 0)
    fuzz::fail("format(parse(line)) does not parse to the same record");
  return 0;
}
