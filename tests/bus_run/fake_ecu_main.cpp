// A minimal ECU process for the bus-run tests, used only when greenwave-ecu is not built: the
// real EcuNode (the firmware under test) on its channel, serviced in a blocking loop.
//   gw_fake_ecu --scenario <file> --node <k> --bus <uri> --clock lockstep|realtime [--trace f]
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace {

// receive(timeout 0) waits up to 20 ms instead, so service() sleeps on the bus between ticks.
class BlockingPort final : public gw::hal::CanPort {
 public:
  explicit BlockingPort(gw::hal::CanPort& p) : p_(p) {}
  gw::hal::Status send(const gw::hal::CanFrame& f) override { return p_.send(f); }
  gw::hal::Status receive(gw::hal::CanFrame& f, std::uint64_t t) override {
    const auto st = p_.receive(f, t == 0 ? 20'000 : t);
    if (st == gw::hal::Status::kOk) idle_ = 0;
    else ++idle_;
    return st;
  }
  gw::hal::CanErrorState error_state() const override { return p_.error_state(); }
  long idle_ = 0;

 private:
  gw::hal::CanPort& p_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, bus, clock = "lockstep";
  int node = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scenario") scenario = v;
    else if (k == "--node") node = std::stoi(v);
    else if (k == "--bus") bus = v;
    else if (k == "--clock") clock = v;
  }
  const auto s = gw::sim::load_scenario(scenario);
  std::string err;
  auto port = gw::hal::open_can_port(bus, err);
  if (!port) {
    std::fprintf(stderr, "fake ecu: %s\n", err.c_str());
    return 1;
  }
  gw::fw::EcuNodeOptions opt;
  opt.mode = clock == "realtime" ? gw::fw::ScheduleMode::realtime : gw::fw::ScheduleMode::lockstep;
  opt.beacon_every_ticks = static_cast<int>(std::max(1L, std::lround(1.0 / (s.rates.v2v_hz * s.rates.control_period_s))));
  auto ecu = std::make_unique<gw::fw::EcuNode>();
  gw::hal::PosixClock posix;
  gw::hal::LockstepClock lockstep;
  if (opt.mode == gw::fw::ScheduleMode::lockstep) {
    BlockingPort bp(*port);
    ecu->init(gw::sim::make_ecu_calibration(s, node - 1), bp, lockstep, opt);
    while (!ecu->stop_requested() && bp.idle_ < 1500) ecu->service();  // 30 s without frames: host gone
  } else {
    ecu->init(gw::sim::make_ecu_calibration(s, node - 1), *port, posix, opt);
    std::uint64_t release = posix.now_ns();
    const auto period = static_cast<std::uint64_t>(s.rates.control_period_s * 1e9);
    std::uint64_t last_rx = ecu->frames_received(), idle = 0;
    while (!ecu->stop_requested() && idle < 3000) {
      release += period;
      posix.sleep_until_ns(release);
      ecu->service_release(release);
      idle = ecu->frames_received() == last_rx ? idle + 1 : 0;
      last_rx = ecu->frames_received();
    }
  }
  return 0;
}
