// libFuzzer target: the bus URI parser (hal/factory/bus_uri). Any text is either refused
// with a message naming the URI or parsed into a scheme and a name whose canonical form is
// the input itself (for slcan: up to the order of its two options) and parses back to the same.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/factory/bus_uri.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hal::BusUri u;
  std::string error;
  if (!hal::parse_bus_uri(text, u, error)) {
    if (error.rfind("bus URI '", 0) != 0) fuzz::fail("a refusal that does not name the URI");
    return 0;
  }
  if (u.name.empty()) fuzz::fail("accepted an empty name");
  const std::string canonical = hal::format_bus_uri(u);
  // slcan's two options may come in either order; the canonical form puts baud first.
  const bool swapped = u.scheme == hal::BusScheme::slcan && u.baud != 0 && u.bitrate != 0 &&
                       text == "slcan:" + u.name + "?bitrate=" + std::to_string(u.bitrate) +
                                   "&baud=" + std::to_string(u.baud);
  if (canonical != text && !swapped) fuzz::fail("the canonical form differs from an accepted URI");
  hal::BusUri again;
  if (!hal::parse_bus_uri(canonical, again, error) || again.scheme != u.scheme || again.name != u.name ||
      again.wake_group != u.wake_group || again.baud != u.baud || again.bitrate != u.bitrate)
    fuzz::fail("the canonical form does not parse back");
  return 0;
}
