#include "tools/trace/e2e_command.hpp"

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/e2e/e2e_receiver.hpp"
#include "tools/trace/trace_input.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;
using gw::fw::E2eStatus;

struct ChannelE2e {
  gw::fw::E2eReceiver rx[kMessageCount];
  bool seen[kMessageCount] = {};
  std::uint8_t last_counter[kMessageCount] = {};
  std::uint64_t first_us = 0;
};

void ts(char* b, std::size_t n, std::uint64_t us) {
  std::snprintf(b, n, "%llu.%06llu", static_cast<unsigned long long>(us / 1000000),
                static_cast<unsigned long long>(us % 1000000));
}

}  // namespace

int trace_e2e(const std::vector<std::string>& paths, bool quiet) {
  TraceInput in(paths);
  if (!in.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
    return 2;
  }
  std::map<std::string, std::unique_ptr<ChannelE2e>> channels;
  ChannelE2e* cur = nullptr;
  std::string cur_name;
  std::map<std::string, std::uint64_t> totals;  // "STATUS" -> count
  std::uint64_t checked = 0;
  sim::trace::TraceLine rec;
  sim::trace::LineKind kind;
  while (in.next(rec, kind)) {
    if (kind != sim::trace::LineKind::frame || rec.frame.extended || rec.frame.rtr) continue;
    const int index = gw::dbc::find_message_index(rec.frame.id);
    if (index < 0 || !kMessages[index].has_e2e) continue;
    if (cur == nullptr || rec.iface != cur_name) {
      cur_name.assign(rec.iface);
      auto& slot = channels[cur_name];
      if (!slot) {
        slot = std::make_unique<ChannelE2e>();
        slot->first_us = rec.timestamp_us;
        for (std::size_t k = 0; k < kMessageCount; ++k)
          if (kMessages[k].has_e2e)
            slot->rx[k] = gw::fw::E2eReceiver(
                gw::fw::E2eConfig{kMessages[k].e2e_data_id, kMessages[k].e2e_max_delta_counter, kMessages[k].e2e_timeout_ms});
      }
      cur = slot.get();
    }
    ChannelE2e& c = *cur;
    const auto& m = kMessages[index];
    const std::uint64_t rel = rec.timestamp_us >= c.first_us ? rec.timestamp_us - c.first_us : 0;
    const auto now_ms = static_cast<std::uint32_t>(rel / 1000U);
    auto& rx = c.rx[index];
    char when[32];
    ts(when, sizeof when, rec.timestamp_us);
    if (!c.seen[index]) rx.reset(now_ms);
    const bool was_timed_out = rx.timed_out();
    if (c.seen[index] && rx.poll(now_ms) == E2eStatus::no_data && !was_timed_out) {
      ++totals["NODATA"];
      if (!quiet)
        std::printf("%s %s %-12s NODATA        no usable frame for more than %u ms\n", when, cur_name.c_str(), m.name,
                    m.e2e_timeout_ms);
    }
    const std::uint8_t counter = rec.frame.len >= 2 ? gw::fw::e2e_counter_of(rec.frame.data) : 0;
    const E2eStatus st = rx.check(rec.frame.data, rec.frame.len, now_ms);
    ++checked;
    const bool first = !c.seen[index];
    c.seen[index] = true;
    const std::uint8_t prev = c.last_counter[index];
    if (st != E2eStatus::wrong_crc) c.last_counter[index] = counter;
    if (st == E2eStatus::ok || (st == E2eStatus::initial && first)) continue;
    if (st == E2eStatus::initial) continue;  // resynchronised after a reported fault
    ++totals[gw::fw::to_string(st)];
    if (quiet) continue;
    std::printf("%s %s %-12s %-13s", when, cur_name.c_str(), m.name, gw::fw::to_string(st));
    switch (st) {
      case E2eStatus::ok_some_lost:
      case E2eStatus::wrong_sequence: {
        const int delta = (counter + gw::fw::kE2eCounterModulo - prev) % gw::fw::kE2eCounterModulo;
        std::printf(" counter %u after %u: %d frame(s) lost\n", counter, prev, delta - 1);
        break;
      }
      case E2eStatus::repeated: std::printf(" counter %u again\n", counter); break;
      case E2eStatus::wrong_crc: {
        const std::uint8_t want = rec.frame.len >= 2 ? gw::fw::e2e_compute_crc(m.e2e_data_id, rec.frame.data, rec.frame.len) : 0;
        std::printf(" CRC 0x%02X, expected 0x%02X for data ID 0x%04X\n", rec.frame.data[0], want, m.e2e_data_id);
        break;
      }
      default: std::printf("\n");
    }
  }
  const bool parsed = in.finish();
  std::uint64_t faults = 0;
  for (const auto& [what, n] : totals) faults += n;
  std::printf("%llu protected frame(s) checked on %zu channel(s): ", static_cast<unsigned long long>(checked),
              channels.size());
  if (faults == 0) std::printf("no E2E fault\n");
  else {
    bool first = true;
    for (const auto& [what, n] : totals) {
      std::printf("%s%llu %s", first ? "" : ", ", static_cast<unsigned long long>(n), what.c_str());
      first = false;
    }
    std::printf("\n");
  }
  if (!parsed) return 1;
  return faults == 0 ? 0 : 1;
}

}  // namespace gw::tools
