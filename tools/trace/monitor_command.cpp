#include "tools/trace/monitor_command.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_receiver.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "tools/trace/out_buffer.hpp"
#include "tools/trace/signal_decode.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Slot {
  hal::CanFrame last;
  std::uint64_t count = 0, count_at_draw = 0;
  double rate_hz = 0;
  gw::fw::E2eReceiver e2e;
  gw::fw::E2eStatus e2e_last = gw::fw::E2eStatus::ok;
  std::uint32_t e2e_faults = 0;
  gw::dbc::Status decode = gw::dbc::Status::ok;
};

struct Bus {
  std::string uri, name;
  std::unique_ptr<hal::CanPort> port;
  Slot slot[kMessageCount];
  std::uint64_t unknown = 0, frames = 0;
};

std::uint64_t mono_ms() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

int term_width() {
  winsize w{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 20) return w.ws_col;
  return 160;
}

}  // namespace

int monitor_buses(const MonitorOptions& opt) {
  std::vector<std::unique_ptr<Bus>> buses;
  for (const auto& uri : opt.uris) {
    std::string error;
    auto b = std::make_unique<Bus>();
    b->uri = uri;
    const auto colon = uri.find(':');
    b->name = colon == std::string::npos ? uri : uri.substr(colon + 1);
    b->port = gw::hal::open_can_port(uri, error);
    if (!b->port) {
      std::fprintf(stderr, "greenwave-trace monitor: %s\n", error.c_str());
      return 2;
    }
    for (std::size_t k = 0; k < kMessageCount; ++k)
      if (kMessages[k].has_e2e)
        b->slot[k].e2e = gw::fw::E2eReceiver(
            gw::fw::E2eConfig{kMessages[k].e2e_data_id, kMessages[k].e2e_max_delta_counter, kMessages[k].e2e_timeout_ms});
    buses.push_back(std::move(b));
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  SignalFormat fmt[kMessageCount][64];
  for (std::size_t k = 0; k < kMessageCount; ++k)
    for (std::size_t i = 0; i < kMessages[k].signal_count && i < 64; ++i) fmt[k][i] = signal_format(kMessages[k].signals[i]);
  const std::uint64_t start = mono_ms();
  std::uint64_t last_draw = start;
  OutBuffer out(stdout);
  std::int64_t raws[64];
  auto draw = [&](std::uint64_t now) {
    const double dt = static_cast<double>(now - last_draw) / 1000.0;
    last_draw = now;
    const std::size_t width = static_cast<std::size_t>(term_width());
    out.put("\x1b[H\x1b[2J");
    std::uint64_t total = 0;
    for (const auto& b : buses) total += b->frames;
    char line[256];
    int n = std::snprintf(line, sizeof line, "greenwave-trace monitor  %zu bus(es)  %llu frames  %.1f s  (Ctrl-C ends)\n",
                          buses.size(), static_cast<unsigned long long>(total), static_cast<double>(now - start) / 1000.0);
    out.put(std::string_view(line, static_cast<std::size_t>(n)));
    n = std::snprintf(line, sizeof line, "%-8s %-4s %-14s %8s %-15s %s\n", "channel", "id", "message", "rate_hz", "e2e", "signals");
    out.put(std::string_view(line, static_cast<std::size_t>(n)));
    for (auto& b : buses) {
      for (std::size_t k = 0; k < kMessageCount; ++k) {
        Slot& s = b->slot[k];
        if (s.count == 0) continue;
        s.rate_hz = dt > 0 ? static_cast<double>(s.count - s.count_at_draw) / dt : 0.0;
        s.count_at_draw = s.count;
        out.reserve();
        const std::size_t line_start = out.size();
        char e2e[32] = "-";
        if (kMessages[k].has_e2e) std::snprintf(e2e, sizeof e2e, "%s/%u", gw::fw::to_string(s.e2e_last), s.e2e_faults);
        n = std::snprintf(line, sizeof line, "%-8s %03X  %-14s %8.1f %-15s", b->name.c_str(), kMessages[k].id,
                          kMessages[k].name, s.rate_hz, e2e);
        out.put(std::string_view(line, static_cast<std::size_t>(n)));
        const auto& m = kMessages[k];
        if (check_frame(m, s.last, raws) != gw::dbc::Status::ok) {
          out.put(" ! ");
          out.put(gw::dbc::to_string(check_frame(m, s.last, raws)));
        } else {
          for (std::size_t i = 0; i < m.signal_count; ++i) {
            if (out.size() - line_start + 24 > width) break;
            const auto& sig = m.signals[i];
            if (std::string_view(sig.name).substr(0, 4) == "E2E_") continue;
            out.put(' ');
            out.put(sig.name);
            out.put('=');
            if (sig.has_value_table) out.put(value_name(sig, raws[i]));
            else put_value(out, sig, fmt[k][i], raws[i]);
          }
        }
        out.put('\n');
      }
      if (b->unknown) {
        n = std::snprintf(line, sizeof line, "%-8s %llu frame(s) with IDs the DBC lacks\n", b->name.c_str(),
                          static_cast<unsigned long long>(b->unknown));
        out.put(std::string_view(line, static_cast<std::size_t>(n)));
      }
    }
    out.flush();
  };
  draw(start);
  const Bus* lost = nullptr;  // a bus whose port closed (an SLCAN peer gone, an interface removed)
  hal::Status lost_status = hal::Status::ok;
  while (!g_stop && lost == nullptr) {
    const std::uint64_t now = mono_ms();
    if (opt.seconds > 0 && static_cast<double>(now - start) >= opt.seconds * 1000.0) break;
    if (now - last_draw >= static_cast<std::uint64_t>(opt.refresh_ms)) draw(now);
    bool any = false;
    for (std::size_t i = 0; i < buses.size(); ++i) {
      Bus& b = *buses[i];
      hal::CanFrame f;
      // Block briefly on the first bus only, so several buses are polled in turn.
      const std::uint64_t wait_us = i == 0 && !any ? 5000 : 0;
      hal::Status st;
      while ((st = b.port->receive(f, any ? 0 : wait_us)) == hal::Status::ok) {
        any = true;
        ++b.frames;
        const int k = f.extended ? -1 : gw::dbc::find_message_index(f.id);
        if (k < 0) {
          ++b.unknown;
          continue;
        }
        Slot& s = b.slot[k];
        s.last = f;
        ++s.count;
        if (kMessages[k].has_e2e) {
          s.e2e_last = s.e2e.check(f.data, f.len, static_cast<std::uint32_t>(mono_ms() - start));
          if (!gw::fw::e2e_usable(s.e2e_last) || s.e2e_last == gw::fw::E2eStatus::ok_some_lost) ++s.e2e_faults;
        }
        if (mono_ms() - last_draw >= static_cast<std::uint64_t>(opt.refresh_ms)) break;
      }
      if ((st == hal::Status::closed || st == hal::Status::io_error) && lost == nullptr) {
        lost = &b;
        lost_status = st;
      }
    }
  }
  draw(mono_ms());
  if (lost != nullptr) {
    std::fprintf(stderr, "greenwave-trace monitor: %s: the bus was lost (%s)\n", lost->uri.c_str(),
                 hal::to_string(lost_status));
    return 1;
  }
  return 0;
}

}  // namespace gw::tools
