#include "hal/factory/can_port_factory.hpp"

#include "hal/factory/bus_uri.hpp"
#include "hal/ringbus/inproc_bus.hpp"
#include "hal/ringbus/ubus.hpp"
#include "hal/slcan/slcan_codec.hpp"
#include "hal/slcan/slcan_host_port.hpp"
#include "hal/socketcan/socketcan_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_can_port(const std::string& uri, std::string& error) {
  BusUri u;
  if (!parse_bus_uri(uri, u, error)) return nullptr;
  switch (u.scheme) {
    case BusScheme::socket_can: return open_socketcan_port(u.name, error);
    case BusScheme::ubus: return open_ubus_port(u.name, u.wake_group, error);
    case BusScheme::inproc: return open_inproc_port(u.name, u.wake_group, error);
    case BusScheme::slcan: {
      const int code = slcan::bitrate_code(u.bitrate != 0 ? u.bitrate : kDefaultSlcanBitrate);
      return open_slcan_port(u.name, u.baud, static_cast<std::uint8_t>(code), error);
    }
  }
  return nullptr;
}

}  // namespace gw::hal
