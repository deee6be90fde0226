// Real-time factor of `greenwave run` on a scenario (default paper-II), lockstep, with the
// ubus transport (one greenwave-ecu process per vehicle) beside the in-process transport
// (same HostSimulator, EcuNodes in the host process), in one invocation. Prints figures;
// asserts nothing (STYLE 10: speed is measured, never a test verdict).
//   bench_bus_run [--scenario paper-II] [--greenwave path] [--ecu-binary path]
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace {

struct Figures {
  int rc = -1;
  double wall_s = 0, planning_s = 0, sim_s = 0, rtf = 0;
  long hold = 0, ticks = 0;
};

Figures run(const std::string& greenwave, const std::string& ecu, const std::string& scenario, const std::string& bus,
            const std::string& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string cmd = fmt::format("'{}' run --scenario '{}' --out '{}' --bus {} --no-plots --progress 0 --ecu-binary '{}' > '{}.stdout' 2>&1",
                                      greenwave, scenario, out, bus, ecu, out);
  Figures f;
  const int st = std::system(cmd.c_str());
  f.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(out + "/bus_report.json");
  if (!in) return f;
  const auto j = nlohmann::json::parse(in);
  f.planning_s = j["planning_wall_s"];
  f.sim_s = j["simulated_s"];
  f.rtf = j["real_time_factor"];
  f.hold = j["hold_ticks"];
  f.ticks = j["run_ticks"];
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  std::string scenario = "paper-II";
  std::string greenwave = (self.parent_path().parent_path() / "sim_host/cli/greenwave").string();
  std::string ecu = (self.parent_path().parent_path() / "sim_host/ecu_main/greenwave-ecu").string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--scenario") scenario = argv[i + 1];
    if (k == "--greenwave") greenwave = argv[i + 1];
    if (k == "--ecu-binary") ecu = argv[i + 1];
  }
  const auto base = std::filesystem::temp_directory_path() / fmt::format("gw_bench_bus_run_{}", ::getpid());
  const std::string ubus_dir = (base / "ubus").string();
  std::filesystem::create_directories(ubus_dir);
  ::setenv("GREENWAVE_UBUS_DIR", ubus_dir.c_str(), 1);
  fmt::print("bench_bus_run: scenario {}, lockstep, {} hardware threads\n", scenario, std::thread::hardware_concurrency());
  fmt::print("{:>8} {:>4} {:>10} {:>10} {:>10} {:>10} {:>12} {:>10}\n", "bus", "rc", "hold", "run ticks", "sim [s]",
             "plan [s]", "run wall [s]", "x realtime");
  for (const char* bus : {"ubus", "inproc"}) {
    const Figures f = run(greenwave, ecu, scenario, bus, (base / bus).string());
    fmt::print("{:>8} {:>4} {:>10} {:>10} {:>10.2f} {:>10.2f} {:>12.2f} {:>10.1f}\n", bus, f.rc, f.hold, f.ticks, f.sim_s,
               f.planning_s, f.wall_s - f.planning_s, f.rtf);
  }
  fmt::print("(run wall = process wall time minus the planning phase; x realtime = simulated / run-phase wall, from "
             "bus_report.json; outputs in {})\n",
             base.string());
  return 0;
}
