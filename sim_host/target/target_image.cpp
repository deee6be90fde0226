#include "sim_host/target/target_image.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "firmware/ecu_node/calibration_image.hpp"
#include "sim_host/runner/ecu_config.hpp"

namespace gw::sim {

std::vector<std::uint8_t> target_calibration(const Scenario& s, int index0, bool deterministic, std::string& error) {
  gw::fw::CalibrationImage img;
  img.cal = make_ecu_calibration(s, index0);
  img.options = make_ecu_node_options(s, index0, deterministic);
  std::vector<std::uint8_t> out(gw::fw::kCalibrationMaxBytes);
  gw::fw::CalibrationError e{};
  const std::size_t n = gw::fw::encode_calibration(img, out.data(), out.size(), e);
  if (n == 0) {
    error = fmt::format("calibration of vehicle {}: {}", index0 + 1, gw::fw::to_string(e));
    return {};
  }
  out.resize(n);
  return out;
}

bool write_target_calibration(const std::string& path, const std::vector<std::uint8_t>& bytes, std::string& error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      error = fmt::format("{}: {}", tmp, std::strerror(errno));
      return false;
    }
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f.flush()) {
      error = fmt::format("{}: write failed: {}", tmp, std::strerror(errno));
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    error = fmt::format("{}: {}", path, ec.message());
    return false;
  }
  return true;
}

std::vector<std::string> qemu_command(const QemuTarget& t) {
  std::vector<std::string> a{t.qemu, "-M", "mps2-an500", "-cpu", "cortex-m7", "-nographic", "-monitor", "none",
                             "-icount", fmt::format("shift={},align=off,sleep=on", t.icount_shift),
                             "-semihosting-config", "enable=on,target=native",
                             "-kernel", t.elf,
                             "-device", fmt::format("loader,file={},addr=0x{:08x},force-raw=on", t.calibration,
                                                    kMps2CalibrationAddress)};
  // UART0: the CAN link (SLCAN); UART1: the console, on QEMU's stdout.
  if (t.can_socket.empty()) {
    a.insert(a.end(), {"-serial", "null"});
  } else {
    a.insert(a.end(), {"-chardev", fmt::format("socket,id=can0,path={},server=on,wait=off", t.can_socket), "-serial",
                       "chardev:can0"});
  }
  a.insert(a.end(), {"-serial", "stdio"});
  return a;
}

std::string find_target_image(const std::string& name) {
  const char* env = std::getenv("GREENWAVE_TARGET_BUILD_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? std::string(env) : std::string(GREENWAVE_SOURCE_DIR) + "/build/cortex-m7";
  const std::string path = dir + "/hal/board/mps2_an500/" + name;
  return std::filesystem::exists(path) ? path : std::string();
}

}  // namespace gw::sim
