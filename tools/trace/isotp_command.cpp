#include "tools/trace/isotp_command.hpp"

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/isotp/isotp_pci.hpp"
#include "firmware/traj_cache/crc32.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "tools/trace/trace_input.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;
namespace tp = gw::fw::isotp;

const char* node_name(gw::dbc::Node n) { return n == gw::dbc::Node::host ? "HOST" : "ECU"; }

struct Transfer {
  bool active = false;
  std::uint64_t start_us = 0, last_us = 0, last_cf_us = 0;
  std::uint32_t size = 0;
  std::vector<std::uint8_t> data;
  std::uint8_t next_sn = 1;
  std::uint32_t cfs = 0, fcs = 0, waits = 0;
  int bs = -1, stmin_raw = -1;
  std::uint64_t min_gap_us = UINT64_MAX;
  std::uint32_t too_fast = 0;  // CF gaps below the announced STmin
};

std::string ts(std::uint64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%llu.%06llu", static_cast<unsigned long long>(us / 1000000),
                static_cast<unsigned long long>(us % 1000000));
  return b;
}

std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}
std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

// Prints the table header; false when the payload is a table whose length or CRC is wrong.
bool describe_table(const std::vector<std::uint8_t>& d) {
  if (d.size() < 4 || std::memcmp(d.data(), "GWTT", 4) != 0) return true;
  if (d.size() < gw::fw::kTableHeaderBytes + gw::fw::kTableCrcBytes) {
    std::printf("      trajectory table: %zu bytes, shorter than its header\n", d.size());
    return false;
  }
  const int points = le16(&d[6]);
  const std::size_t want = gw::fw::serialized_table_size(points);
  const bool len_ok = want == d.size();
  bool crc_ok = false;
  if (len_ok) crc_ok = gw::fw::crc32(d.data(), d.size() - 4) == le32(&d[d.size() - 4]);
  const bool version_ok = d[4] == gw::fw::kTableFormatVersion;
  std::printf("      trajectory table v%u%s, status %u, %d points, s0 %.3f m, ds %.3f m, t0 %.3f s, %zu bytes%s, CRC-32 %s\n",
              d[4], version_ok ? "" : " (unknown version)", d[5], points, static_cast<std::int32_t>(le32(&d[8])) * 1e-3,
              le16(&d[12]) * 1e-3, le32(&d[16]) * 1e-3, d.size(), len_ok ? "" : " (the point count needs another size)",
              len_ok ? (crc_ok ? "ok" : "MISMATCH") : "not checked");
  return len_ok && crc_ok && version_ok;
}

}  // namespace

int trace_isotp(const std::vector<std::string>& paths) {
  TraceInput in(paths);
  if (!in.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
    return 2;
  }
  // data message index -> its flow-control message index, and the reverse.
  int fc_of[kMessageCount], data_of_fc[kMessageCount];
  for (std::size_t k = 0; k < kMessageCount; ++k) fc_of[k] = data_of_fc[k] = -1;
  for (std::size_t k = 0; k < kMessageCount; ++k) {
    if (!kMessages[k].is_iso_tp) continue;
    const std::string fc = std::string(kMessages[k].name) + "Fc";
    for (std::size_t j = 0; j < kMessageCount; ++j)
      if (fc == kMessages[j].name) {
        fc_of[k] = static_cast<int>(j);
        data_of_fc[j] = static_cast<int>(k);
      }
  }
  std::map<std::pair<std::string, int>, Transfer> live;
  std::uint64_t complete = 0, failed = 0;
  bool tables_ok = true;
  auto finish = [&](const std::string& ch, int k, Transfer& t, const char* how, bool ok) {
    const auto& m = kMessages[k];
    std::printf("%s %-5s %s -> %s  %s .. %s  %8.3f ms  %5u/%5u bytes  %4u CF  %3u FC%s", ch.c_str(), m.name,
                node_name(m.sender), fc_of[k] >= 0 ? node_name(kMessages[fc_of[k]].sender) : "?", ts(t.start_us).c_str(),
                ts(t.last_us).c_str(), static_cast<double>(t.last_us - t.start_us) / 1000.0,
                static_cast<unsigned>(t.data.size()), t.size, t.cfs, t.fcs, t.waits ? " (WAIT)" : "");
    if (t.bs >= 0) std::printf("  BS %d STmin %u us", t.bs, tp::st_min_to_us(static_cast<std::uint8_t>(t.stmin_raw)));
    if (t.min_gap_us != UINT64_MAX) std::printf("  min CF gap %llu us", static_cast<unsigned long long>(t.min_gap_us));
    if (t.too_fast) std::printf(" (%u below STmin)", t.too_fast);
    std::printf("  %s\n", how);
    if (ok) {
      ++complete;
      tables_ok = describe_table(t.data) && tables_ok;
    } else {
      ++failed;
    }
    t = Transfer{};
  };
  sim::trace::TraceLine rec;
  sim::trace::LineKind kind;
  std::string name;
  while (in.next(rec, kind)) {
    const auto& f = rec.frame;
    if (kind != sim::trace::LineKind::frame || f.extended || f.rtr || f.len == 0) continue;
    const int idx = gw::dbc::find_message_index(f.id);
    if (idx < 0) continue;
    const bool is_data = kMessages[idx].is_iso_tp && fc_of[idx] >= 0;
    const bool is_fc = data_of_fc[idx] >= 0;
    if (!is_data && !is_fc) continue;
    name.assign(rec.iface);
    const int k = is_data ? idx : data_of_fc[idx];
    Transfer& t = live[{name, k}];
    const tp::PciType type = tp::pci_type(f.data[0]);
    if (is_fc) {
      if (type != tp::PciType::flow_control || !t.active) continue;
      ++t.fcs;
      t.last_us = rec.timestamp_us;
      const auto fs = static_cast<std::uint8_t>(f.data[0] & 0x0F);
      if (f.len >= 3 && t.bs < 0) {
        t.bs = f.data[1];
        t.stmin_raw = f.data[2];
      }
      if (fs == static_cast<std::uint8_t>(tp::FlowStatus::wait)) ++t.waits;
      if (fs == static_cast<std::uint8_t>(tp::FlowStatus::overflow)) finish(name, k, t, "OVERFLOW (receiver refused)", false);
      continue;
    }
    if (type == tp::PciType::single) {
      if (t.active) finish(name, k, t, "ABORTED by a single frame", false);
      const tp::SingleFrameInfo sf = tp::read_sf_pci(f.data, f.len);  // 4-bit SF_DL or the CAN FD escape
      t.start_us = t.last_us = rec.timestamp_us;
      t.size = sf.sf_dl;
      if (!sf.valid) {
        finish(name, k, t, "BAD single frame length", false);
        continue;
      }
      t.data.assign(f.data + sf.data_offset, f.data + sf.data_offset + sf.sf_dl);
      finish(name, k, t, "complete (single frame)", true);
    } else if (type == tp::PciType::first) {
      if (t.active) finish(name, k, t, "ABORTED by a new first frame", false);
      const auto ff = tp::read_ff_pci(f.data, f.len);
      t.start_us = t.last_us = rec.timestamp_us;
      if (!ff.valid) {
        finish(name, k, t, "BAD first frame", false);
        continue;
      }
      t.active = true;
      t.size = ff.ff_dl;
      t.data.reserve(ff.ff_dl < (1U << 20) ? ff.ff_dl : (1U << 20));
      t.data.assign(f.data + ff.data_offset, f.data + f.len);
      t.last_cf_us = rec.timestamp_us;
    } else if (type == tp::PciType::consecutive) {
      if (!t.active) continue;  // a CF outside a transfer (trace started mid-way)
      const std::uint8_t sn = f.data[0] & 0x0F;
      t.last_us = rec.timestamp_us;
      if (sn != t.next_sn) {
        char why[64];
        std::snprintf(why, sizeof why, "SEQUENCE ERROR (SN %u, expected %u)", sn, t.next_sn);
        finish(name, k, t, why, false);
        continue;
      }
      t.next_sn = static_cast<std::uint8_t>((t.next_sn + 1) & 0x0F);
      ++t.cfs;
      if (t.cfs > 1 || t.fcs > 0) {
        const std::uint64_t gap = rec.timestamp_us - t.last_cf_us;
        if (t.cfs > 1 && gap < t.min_gap_us) t.min_gap_us = gap;
        if (t.cfs > 1 && t.stmin_raw >= 0 && gap < tp::st_min_to_us(static_cast<std::uint8_t>(t.stmin_raw))) ++t.too_fast;
      }
      t.last_cf_us = rec.timestamp_us;
      const std::size_t room = t.size - t.data.size();
      const std::size_t n = static_cast<std::size_t>(f.len - 1) < room ? static_cast<std::size_t>(f.len - 1) : room;
      t.data.insert(t.data.end(), f.data + 1, f.data + 1 + n);
      if (t.data.size() >= t.size) finish(name, k, t, "complete", true);
    }
  }
  for (auto& [key, t] : live)
    if (t.active) finish(key.first, key.second, t, "TRUNCATED (trace ends)", false);
  const bool parsed = in.finish();
  std::printf("%llu transfer(s) complete, %llu incomplete\n", static_cast<unsigned long long>(complete),
              static_cast<unsigned long long>(failed));
  return parsed && failed == 0 && tables_ok ? 0 : 1;
}

}  // namespace gw::tools
