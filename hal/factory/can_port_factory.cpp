#include "hal/factory/can_port_factory.hpp"

#include "hal/ringbus/inproc_bus.hpp"
#include "hal/ringbus/ubus.hpp"
#include "hal/socketcan/socketcan_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_can_port(const std::string& uri, std::string& error) {
  const auto colon = uri.find(':');
  if (colon == std::string::npos) {
    error = "bus URI '" + uri + "' has no scheme (expected socketcan:<if>, ubus:<channel> or inproc:<channel>)";
    return nullptr;
  }
  const std::string scheme = uri.substr(0, colon);
  const std::string rest = uri.substr(colon + 1);
  if (scheme == "socketcan") return open_socketcan_port(rest, error);
  if (scheme == "ubus") return open_ubus_port(rest, error);
  if (scheme == "inproc") return open_inproc_port(rest, error);
  error = "bus URI '" + uri + "': unknown scheme '" + scheme + "' (expected socketcan, ubus or inproc)";
  return nullptr;
}

}  // namespace gw::hal
