#include "sim_host/cli/ecu_target_option.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

#include "sim_host/target/target_image.hpp"

namespace gw::sim {

namespace {

// The first executable `name` on PATH, "" if none.
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const std::string c = (d.empty() ? "." : d) + "/" + name;
    if (::access(c.c_str(), X_OK) == 0) return c;
  }
  return {};
}

}  // namespace

std::string check_ecu_target(const RunOptions& o, const Scenario& s, EcuTarget& out) {
  const std::string& v = o.ecu_target;
  const int n = static_cast<int>(s.platoon.size());
  const std::string kind = v.substr(0, v.find(':'));
  if (kind != "qemu" || v.size() <= 5)
    return fmt::format("--ecu-target expects qemu:K (K the vehicle whose ECU runs on the emulated Cortex-M7), not '{}'", v);
  const std::string k = v.substr(5);
  char* end = nullptr;
  const long node = std::strtol(k.c_str(), &end, 10);
  if (end == k.c_str() || *end != '\0' || node < 1 || node > n)
    return fmt::format("--ecu-target {}: scenario '{}' has vehicles 1..{}", v, s.name, n);
  if (o.controller != "eco-cacc") return "--ecu-target needs the Eco-CACC ECUs (not --controller baseline)";
  const std::string scheme = o.bus.substr(0, o.bus.find(':'));
  if (scheme != "ubus")
    return fmt::format("--ecu-target runs beside greenwave-ecu processes on ubus; it does not apply to --bus {}", o.bus);
  if (o.attach) return "--ecu-target does not apply with --attach (this run starts the target)";
  if (o.clock != "lockstep")
    return "--ecu-target runs in lockstep (the emulated core's time is its instruction count, not real time)";
  if (!o.faults.empty()) return "--faults does not apply with --ecu-target (the target ECU takes no injected restart or stall)";
  if (o.ecu_traces) return "--ecu-traces does not apply with --ecu-target (the target image has no file system)";
  out.node = static_cast<int>(node);
  out.image = find_target_image("greenwave-ecu-m7.elf");
  if (out.image.empty())
    return "--ecu-target: the target image greenwave-ecu-m7.elf is not built (cmake --preset cortex-m7 && "
           "cmake --build --preset cortex-m7, or set GREENWAVE_TARGET_BUILD_DIR)";
  out.qemu = on_path("qemu-system-arm");
  if (out.qemu.empty()) return "--ecu-target: qemu-system-arm not found on PATH (Debian package qemu-system-arm; tools/bootstrap installs it)";
  return {};
}

}  // namespace gw::sim
