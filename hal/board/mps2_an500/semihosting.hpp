// Arm semihosting (Arm "Semihosting for AArch32 and AArch64", v2.0): how an image under a
// debugger or QEMU (-semihosting-config enable=on) ends with an exit code. Only
// SYS_EXIT_EXTENDED is used; the console is a UART (console.hpp).
#pragma once

namespace gw::board {

[[noreturn]] void semihosting_exit(int code);

}  // namespace gw::board
