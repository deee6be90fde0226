// inproc:<channel> — the broadcast ring on the heap, shared by every port opened on the
// same channel name in this process (thread-safe). For unit tests.
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, std::string& error);
// The same on wake group `wake_group` ("" = none; wake_group.hpp): a heap group shared by every
// port of this process opened on that name, alive while one holds it.
std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, const std::string& wake_group,
                                          std::string& error);

}  // namespace gw::hal
