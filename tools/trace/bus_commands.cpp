#include "tools/trace/bus_commands.hpp"

#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include "hal/factory/can_port_factory.hpp"
#include "sim_host/trace/candump_reader.hpp"
#include "sim_host/trace/candump_writer.hpp"

namespace gw::tools {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// The log's interface column: the URI without its scheme and options (?wake=, ?baud=).
std::string channel_of(const std::string& uri) {
  const auto colon = uri.find(':');
  const std::string rest = colon == std::string::npos ? uri : uri.substr(colon + 1);
  return rest.substr(0, rest.find('?'));
}

std::uint64_t wall_us() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}
}  // namespace

int record_bus(const std::string& uri, const std::string& log_path, std::uint64_t max_frames, double seconds) {
  std::string error;
  auto port = gw::hal::open_can_port(uri, error);
  if (!port) {
    std::cerr << "greenwave-trace: " << error << '\n';
    return 2;
  }
  gw::sim::trace::CandumpWriter writer(log_path, channel_of(uri));
  if (!writer.ok()) {
    std::cerr << "greenwave-trace: " << writer.error() << '\n';
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t n = 0;
  gw::hal::Status lost = gw::hal::Status::ok;  // closed / I/O error: the bus went away
  while (!g_stop && (max_frames == 0 || n < max_frames)) {
    if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= seconds) break;
    gw::hal::CanFrame f;
    const gw::hal::Status s = port->receive(f, 100000);
    if (s == gw::hal::Status::ok) {
      writer.record(wall_us(), f);
      ++n;
    } else if (s == gw::hal::Status::closed || s == gw::hal::Status::io_error) {
      lost = s;
      break;
    }
  }
  writer.close();
  std::cerr << "greenwave-trace: recorded " << n << " frame(s) from " << uri;
  if (lost != gw::hal::Status::ok) std::cerr << ", then the bus was lost (" << gw::hal::to_string(lost) << ")";
  std::cerr << '\n';
  return lost == gw::hal::Status::ok ? 0 : 1;
}

int replay_log(const std::string& log_path, const std::string& uri, bool as_fast_as_possible) {
  std::ifstream in(log_path);
  if (!in) {
    std::cerr << "greenwave-trace: " << log_path << ": cannot open\n";
    return 2;
  }
  std::string error;
  auto port = gw::hal::open_can_port(uri, error);
  if (!port) {
    std::cerr << "greenwave-trace: " << error << '\n';
    return 2;
  }
  gw::sim::trace::CandumpReader reader(in);
  gw::sim::trace::CandumpRecord rec;
  bool first = true;
  std::uint64_t t0 = 0;
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t sent = 0, failed = 0;
  while (reader.next(rec)) {
    if (first) {
      t0 = rec.timestamp_us;
      first = false;
    }
    if (!as_fast_as_possible && rec.timestamp_us > t0)
      std::this_thread::sleep_until(start + std::chrono::microseconds(rec.timestamp_us - t0));
    if (port->send(rec.frame) == gw::hal::Status::ok) ++sent;
    else ++failed;
  }
  for (const auto& e : reader.errors()) std::cerr << log_path << ":" << e.line << ": " << e.message << '\n';
  std::cerr << "greenwave-trace: replayed " << sent << " frame(s) onto " << uri;
  if (failed) std::cerr << ", " << failed << " failed to send";
  std::cerr << '\n';
  return reader.malformed() == 0 && failed == 0 ? 0 : 1;
}

}  // namespace gw::tools
