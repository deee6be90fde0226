// The MPS2 AN500 board as the ECU image sees it: its clock, its CAN link (UART0, SLCAN) and its
// console (UART1). board_init() starts all three; an image's entry point is gw_image_main()
// (called after the static constructors), its return value the exit code reported through
// semihosting. Fault handlers print the fault's registers on the console and exit with 3.
#pragma once

#include "firmware/ecu_node/calibration_image.hpp"
#include "hal/board/mps2_an500/cmsdk_uart.hpp"
#include "hal/board/mps2_an500/console.hpp"
#include "hal/board/mps2_an500/systick_clock.hpp"

namespace gw::board {

void board_init();
SysTickClock& clock();
CmsdkUart& can_uart();
// The calibration sector's bytes (mps2_an500.ld CALIB).
const std::uint8_t* calibration_sector();
std::size_t calibration_sector_size();
// Reads the calibration sector into image; false (the reason printed on the console as
// "error calibration <why>") when no valid calibration is flashed.
bool read_calibration(fw::CalibrationImage& image);
// The main stack (reset, init, interrupts): its size and its deepest use so far [bytes].
std::size_t main_stack_size();
std::size_t main_stack_high_water();

}  // namespace gw::board

// Defined by each image (ecu_image_main.cpp, plan_image_main.cpp).
int gw_image_main();
