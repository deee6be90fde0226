// What the host gives a target ECU image (docs/target.md): its calibration sector, written
// from a scenario for one vehicle (firmware/ecu_node/calibration_image.hpp, the same
// calibration and node options a greenwave-ecu process of that vehicle builds), and the QEMU
// command line that boots an image on the mps2-an500 board with it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// The calibration sector of vehicle index0 (0-based); empty and `error` set on failure.
std::vector<std::uint8_t> target_calibration(const Scenario& s, int index0, bool deterministic, std::string& error);
// Writes it to `path` (a temporary file renamed into place); false and `error` on failure.
bool write_target_calibration(const std::string& path, const std::vector<std::uint8_t>& bytes, std::string& error);

// The board's calibration sector address (hal/board/mps2_an500/mps2_an500.ld CALIB).
inline constexpr std::uint32_t kMps2CalibrationAddress = 0x00200000U;

struct QemuTarget {
  std::string qemu = "qemu-system-arm";
  std::string elf;          // the image (hal/board/mps2_an500: greenwave-ecu-m7.elf, greenwave-plan-m7.elf)
  std::string calibration;  // the calibration sector file
  std::string can_socket;   // UART0 (SLCAN) as a UNIX socket QEMU listens on; "" = not connected
  // -icount shift: one instruction is 2^shift ns of virtual time, so the image's SysTick
  // figures count instructions (docs/target.md "Timing").
  int icount_shift = 0;
};

// argv of qemu-system-arm for the target (argv[0] = qemu).
std::vector<std::string> qemu_command(const QemuTarget& t);

// The built target image `name` (e.g. "greenwave-ecu-m7.elf"): $GREENWAVE_TARGET_BUILD_DIR or
// <source>/build/cortex-m7, under hal/board/mps2_an500/; "" when it is not built.
std::string find_target_image(const std::string& name);

}  // namespace gw::sim
