// Figures: how fast can a lockstep host drive 20 ECU processes over ubus?
// Topology as docs/bus_protocol.md: one channel per vehicle. Per 10 ms tick the host sends each ECU
// vehicle state, radar and the sync frame; each ECU answers with speed command, status and
// V2V beacon once it has the sync. rt_factor = simulated seconds per wall second.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/ringbus/ubus.hpp"

namespace {

using gw::hal::CanFrame;
using gw::hal::Status;

constexpr std::uint32_t kSync = 0x010, kState = 0x100, kRadar = 0x101;
constexpr std::uint32_t kQuit = 0xFFFFFFFF;

CanFrame frame(std::uint32_t id, std::uint32_t value) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  std::memcpy(f.data, &value, 4);
  return f;
}

[[noreturn]] void ecu_main(const std::string& channel) {
  std::string error;
  auto port = gw::hal::open_ubus_port(channel, error);
  if (!port) _exit(2);
  port->send(frame(0x7F0, 0));  // joined
  CanFrame f;
  for (;;) {
    if (port->receive(f, 10'000'000) != Status::ok) _exit(3);
    if (f.id != kSync) continue;
    std::uint32_t tick = 0;
    std::memcpy(&tick, f.data, 4);
    if (tick == kQuit) _exit(0);
    port->send(frame(0x200, tick));  // speed command
    port->send(frame(0x201, tick));  // status
    port->send(frame(0x202, tick));  // V2V beacon
  }
}

void BM_UbusLockstep(benchmark::State& state) {
  const int ecus = static_cast<int>(state.range(0));
  setenv("GREENWAVE_UBUS_DIR", "/tmp", 0);
  std::vector<std::string> channels;
  std::vector<std::unique_ptr<gw::hal::CanPort>> ports;
  std::vector<pid_t> pids;
  std::string error;
  for (int i = 0; i < ecus; ++i) {
    channels.push_back("bench" + std::to_string(getpid()) + "-v" + std::to_string(i));
    ports.push_back(gw::hal::open_ubus_port(channels.back(), error));
    if (!ports.back()) {
      state.SkipWithError(error.c_str());
      return;
    }
    const pid_t pid = fork();
    if (pid == 0) ecu_main(channels.back());
    pids.push_back(pid);
  }
  CanFrame f;
  for (auto& p : ports) {
    while (p->receive(f, 10'000'000) == Status::ok && f.id != 0x7F0) {
    }
  }
  std::uint32_t tick = 0;
  for (auto _ : state) {
    ++tick;
    for (auto& p : ports) {
      p->send(frame(kState, tick));
      p->send(frame(kRadar, tick));
      p->send(frame(kSync, tick));
    }
    for (auto& p : ports) {
      for (int got = 0; got < 3;) {
        if (p->receive(f, 10'000'000) != Status::ok) {
          state.SkipWithError("ECU late");
          break;
        }
        ++got;
      }
    }
  }
  for (auto& p : ports) p->send(frame(kSync, kQuit));
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  for (auto& c : channels) gw::hal::ubus_remove(c);
  // One iteration = one 10 ms tick of simulated time.
  state.counters["rt_factor"] = benchmark::Counter(0.010 * static_cast<double>(state.iterations()),
                                                   benchmark::Counter::kIsRate);
  state.counters["frames_per_s"] = benchmark::Counter(6.0 * ecus * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UbusLockstep)->Arg(1)->Arg(20)->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// Cost of one frame through the ring within one process (send + receive, no sleeping).
void BM_UbusSendReceive(benchmark::State& state) {
  setenv("GREENWAVE_UBUS_DIR", "/tmp", 0);
  const std::string channel = "benchsr" + std::to_string(getpid());
  std::string error;
  auto tx = gw::hal::open_ubus_port(channel, error);
  auto rx = gw::hal::open_ubus_port(channel, error);
  CanFrame f = frame(0x123, 1);
  for (auto _ : state) {
    tx->send(f);
    rx->receive(f, 0);
    benchmark::DoNotOptimize(f);
  }
  gw::hal::ubus_remove(channel);
}
BENCHMARK(BM_UbusSendReceive);

}  // namespace

BENCHMARK_MAIN();
