// slcan:PATH on the host: a PosixByteStream at PATH and an initiator SlcanPort over it,
// opened (C, S<n>, O written) before it is returned; the port writes C when it is destroyed.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

// baud 0 = PosixByteStream::kDefaultBaud on a tty; bitrate_code = the n of S<n> (0..8).
// nullptr and `error` ("slcan: PATH: ...") on failure.
std::unique_ptr<CanPort> open_slcan_port(const std::string& path, std::uint32_t baud, std::uint8_t bitrate_code,
                                         std::string& error);

}  // namespace gw::hal
