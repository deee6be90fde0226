#include "tools/trace/stats_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/can_status.hpp"
#include "sim_host/trace/bus_load.hpp"
#include "tools/busload/frame_bits.hpp"
#include "tools/trace/trace_input.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;

struct Series {
  std::uint64_t frames = 0;
  std::uint64_t first_us = 0, last_us = 0;
  // Welford running mean and variance of the inter-arrival period (µs).
  double mean = 0.0, m2 = 0.0;
  std::uint64_t periods = 0;
  double max_dev_us = 0.0;  // max |period − cycle| over the periods without missing frames
  std::uint64_t missing = 0, late = 0, early = 0, duplicate = 0;
  std::uint64_t first_missing_us = 0, first_late_us = 0, first_early_us = 0, first_duplicate_us = 0;
  // The previous frame's payload, for the duplicate test.
  std::uint8_t last_len = 0;
  bool last_rtr = false;
  std::uint8_t last_data[64] = {};

  bool same_payload(const hal::CanFrame& f) const {
    return f.len == last_len && f.rtr == last_rtr && (f.rtr || std::memcmp(f.data, last_data, f.len) == 0);
  }
  void remember(const hal::CanFrame& f) {
    last_len = f.len;
    last_rtr = f.rtr;
    std::memcpy(last_data, f.data, f.len);
  }
  // `f` = nullptr for series without a cycle time (IDs the DBC lacks).
  void add(std::uint64_t t, double cycle_us, const StatsOptions& opt, const hal::CanFrame* f) {
    if (frames++ == 0) {
      first_us = last_us = t;
      if (f != nullptr) remember(*f);
      return;
    }
    const double p = t >= last_us ? static_cast<double>(t - last_us) : -static_cast<double>(last_us - t);
    last_us = t;
    ++periods;
    const double d = p - mean;
    mean += d / static_cast<double>(periods);
    m2 += d * (p - mean);
    if (cycle_us <= 0 || f == nullptr) return;
    const double k = std::floor(p / cycle_us + 0.5) - 1.0;  // frames that should lie between
    if (k >= 1.0) {
      if (missing == 0) first_missing_us = t;
      missing += static_cast<std::uint64_t>(k);
    } else {
      max_dev_us = std::max(max_dev_us, std::fabs(p - cycle_us));
      if (p > (1.0 + opt.late_tolerance) * cycle_us) {
        if (late == 0) first_late_us = t;
        ++late;
      } else if (p < opt.early_fraction * cycle_us) {
        if (p < opt.duplicate_window_ms * 1000.0 && same_payload(*f)) {
          if (duplicate == 0) first_duplicate_us = t;
          ++duplicate;
        } else {
          if (early == 0) first_early_us = t;
          ++early;
        }
      }
    }
    remember(*f);
  }
  double jitter_us() const { return periods > 1 ? std::sqrt(m2 / static_cast<double>(periods - 1)) : 0.0; }
};

struct Channel {
  Series msg[kMessageCount];
  std::map<std::pair<bool, std::uint32_t>, Series> unknown;
  std::uint64_t frames = 0, error_frames = 0, fd_frames = 0;
  std::uint64_t worst_bits = 0, exact_bits = 0;
  std::uint64_t fd_data_bits = 0;  // CAN FD data-phase bits (BRS), at the data bit rate
  std::uint64_t first_us = 0, last_us = 0;
};

std::string ts(std::uint64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%llu.%06llu", static_cast<unsigned long long>(us / 1000000),
                static_cast<unsigned long long>(us % 1000000));
  return b;
}

}  // namespace

int trace_stats(const std::vector<std::string>& paths, const StatsOptions& opt) {
  TraceInput in(paths);
  if (!in.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
    return 2;
  }
  std::map<std::string, std::unique_ptr<Channel>> channels;
  Channel* cur = nullptr;
  std::string cur_name;
  sim::trace::TraceLine rec;
  sim::trace::LineKind kind;
  const std::uint64_t from_us = opt.from_s >= 0 ? static_cast<std::uint64_t>(opt.from_s * 1e6 + 0.5) : 0;
  const std::uint64_t to_us = opt.to_s >= 0 ? static_cast<std::uint64_t>(opt.to_s * 1e6 + 0.5) : UINT64_MAX;
  std::uint64_t outside = 0;  // frames before --from or after --to
  while (in.next(rec, kind)) {
    if (rec.timestamp_us < from_us || rec.timestamp_us > to_us) {
      ++outside;
      continue;
    }
    if (cur == nullptr || rec.iface != cur_name) {
      cur_name.assign(rec.iface);
      auto& slot = channels[cur_name];
      if (!slot) slot = std::make_unique<Channel>();
      cur = slot.get();
    }
    Channel& c = *cur;
    // The span of the channel's timestamps (a merged log need not be in time order).
    if (c.frames++ == 0) c.first_us = c.last_us = rec.timestamp_us;
    c.first_us = std::min(c.first_us, rec.timestamp_us);
    c.last_us = std::max(c.last_us, rec.timestamp_us);
    if (kind == sim::trace::LineKind::error) {
      ++c.error_frames;
      continue;
    }
    const auto& f = rec.frame;
    if (f.fd) {
      const FdFrameBits b = worst_case_fd_frame_bits(f.len, f.extended, (f.fd_flags & hal::kCanFdBrs) != 0);
      c.worst_bits += b.nominal;
      c.exact_bits += b.nominal;
      c.fd_data_bits += b.data;
      ++c.fd_frames;
    } else {
      c.worst_bits += sim::trace::worst_case_bits(f);
      c.exact_bits += sim::trace::exact_bits(f);
    }
    const int index = f.extended ? -1 : gw::dbc::find_message_index(f.id);
    if (index < 0) {
      c.unknown[{f.extended, f.id}].add(rec.timestamp_us, 0, opt, nullptr);
      continue;
    }
    c.msg[index].add(rec.timestamp_us, kMessages[index].cycle_time_ms * 1000.0, opt, &f);
  }
  if (in.untimed() != 0)
    std::fprintf(stderr, "%s: %llu frame(s) have no timestamp: periods and load are meaningless for them\n",
                 in.name().c_str(), static_cast<unsigned long long>(in.untimed()));
  std::uint64_t total = 0;
  for (const auto& [name, cp] : channels) {
    const Channel& c = *cp;
    total += c.frames;
    const double dur = c.last_us > c.first_us ? static_cast<double>(c.last_us - c.first_us) * 1e-6 : 0.0;
    std::printf("channel %s: %llu frames over %.6f s (%s .. %s)", name.c_str(), static_cast<unsigned long long>(c.frames),
                dur, ts(c.first_us).c_str(), ts(c.last_us).c_str());
    if (dur > 0)
      std::printf(", bus load %.3f %% worst case, %.3f %% exact at %.0f bit/s\n",
                  100.0 * (static_cast<double>(c.worst_bits) / opt.bitrate + static_cast<double>(c.fd_data_bits) / opt.data_bitrate) / dur,
                  100.0 * (static_cast<double>(c.exact_bits) / opt.bitrate + static_cast<double>(c.fd_data_bits) / opt.data_bitrate) / dur,
                  opt.bitrate);
    else
      std::printf(", bus load n/a (needs two timestamps)\n");
    if (c.error_frames) std::printf("  %llu error frame(s)\n", static_cast<unsigned long long>(c.error_frames));
    if (c.fd_frames)
      std::printf("  %llu CAN FD frame(s): counted with the CAN FD worst case in both loads, data phase at %.0f bit/s with BRS\n",
                  static_cast<unsigned long long>(c.fd_frames), opt.data_bitrate);
    std::printf("  %-5s %-16s %9s %10s %9s %10s %10s %8s %6s %6s %6s %-18s %-18s %-18s %s\n", "id", "message", "frames",
                "period_ms", "cycle_ms", "jitter_ms", "maxdev_ms", "missing", "late", "early", "dup", "first_missing",
                "first_late", "first_early", "first_dup");
    for (std::size_t k = 0; k < kMessageCount; ++k) {
      const Series& s = c.msg[k];
      if (s.frames == 0) continue;
      const auto& m = kMessages[k];
      char cyc[16];
      if (m.cycle_time_ms) std::snprintf(cyc, sizeof cyc, "%u", m.cycle_time_ms);
      else std::snprintf(cyc, sizeof cyc, "event");
      std::printf("  %03X   %-16s %9llu %10.4f %9s %10.4f %10.4f %8llu %6llu %6llu %6llu %-18s %-18s %-18s %s\n", m.id,
                  m.name, static_cast<unsigned long long>(s.frames), s.mean / 1000.0, cyc, s.jitter_us() / 1000.0,
                  m.cycle_time_ms ? s.max_dev_us / 1000.0 : 0.0, static_cast<unsigned long long>(s.missing),
                  static_cast<unsigned long long>(s.late), static_cast<unsigned long long>(s.early),
                  static_cast<unsigned long long>(s.duplicate), s.missing ? ts(s.first_missing_us).c_str() : "-",
                  s.late ? ts(s.first_late_us).c_str() : "-", s.early ? ts(s.first_early_us).c_str() : "-",
                  s.duplicate ? ts(s.first_duplicate_us).c_str() : "-");
    }
    for (const auto& [key, s] : c.unknown) {
      char id[16];
      std::snprintf(id, sizeof id, key.first ? "%08X" : "%03X", key.second);
      std::printf("  %-5s %-16s %9llu %10.4f %9s  (ID not in the DBC, first at %s)\n", id, "?",
                  static_cast<unsigned long long>(s.frames), s.mean / 1000.0, "-", ts(s.first_us).c_str());
    }
  }
  std::printf("total %llu frames on %zu channel(s)\n", static_cast<unsigned long long>(total), channels.size());
  const bool ok = in.finish();
  if (total == 0 && in.malformed() == 0) {
    if (outside != 0)
      std::fprintf(stderr, "greenwave-trace stats: no frames inside --from/--to (%llu frame(s) outside it)\n",
                   static_cast<unsigned long long>(outside));
    else
      std::fprintf(stderr, "greenwave-trace stats: no frames\n");
    return 1;
  }
  return ok ? 0 : 1;
}

}  // namespace gw::tools
