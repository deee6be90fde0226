// inproc:<channel> — the broadcast ring on the heap, shared by every port opened on the
// same channel name in this process (thread-safe). For unit tests.
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, std::string& error);

}  // namespace gw::hal
