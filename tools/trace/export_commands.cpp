#include "tools/trace/export_commands.hpp"

#include <cstdio>

#include "sim_host/trace/pcap_writer.hpp"
#include "sim_host/trace/pcapng_writer.hpp"
#include "tools/trace/merged_input.hpp"
#include "tools/trace/out_buffer.hpp"

namespace gw::tools {

namespace {

using sim::trace::LineKind;
using sim::trace::TraceLine;

int open_failed(const std::string& error) {
  std::fprintf(stderr, "greenwave-trace: %s\n", error.c_str());
  return 2;
}

void report_error_frames(std::uint64_t errors) {
  if (errors) std::fprintf(stderr, "%llu error frame(s) not exported\n", static_cast<unsigned long long>(errors));
}

bool ends_with(const std::string& s, const char* tail) {
  const std::string t = tail;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// `quiet_through`: the lines of a single input already reported by a first pass.
int export_pcapng(const std::vector<std::string>& logs, const std::string& path, std::uint64_t quiet_through) {
  MergedTraceInput in(logs);
  if (!in.ok()) return open_failed(in.error());
  in.quiet_through(quiet_through);
  sim::trace::PcapngWriter out(path);
  if (!out.ok()) return open_failed(out.error());
  TraceLine rec;
  LineKind kind;
  std::size_t source = 0;
  std::uint64_t errors = 0;
  while (in.next(rec, kind, source)) {
    if (kind == LineKind::error) {
      ++errors;
      continue;
    }
    out.write(rec.timestamp_us, rec.iface, rec.frame);
  }
  if (!out.close()) {
    std::fprintf(stderr, "greenwave-trace: %s: write error\n", path.c_str());
    return 2;
  }
  report_error_frames(errors);
  return in.finish() ? 0 : 1;
}

}  // namespace

int export_pcap(const std::vector<std::string>& logs, const std::string& path) {
  if (logs.size() > 1 || ends_with(path, ".pcapng")) return export_pcapng(logs, path, 0);
  MergedTraceInput in(logs);
  if (!in.ok()) return open_failed(in.error());
  std::string channel, second;
  std::uint64_t errors = 0, second_at_line = 0;
  {
    sim::trace::PcapWriter out(path);
    if (!out.ok()) return open_failed(out.error());
    TraceLine rec;
    LineKind kind;
    std::size_t source = 0;
    bool first = true;
    while (in.next(rec, kind, source)) {
      if (kind == LineKind::error) {
        ++errors;
        continue;
      }
      if (first) {
        channel.assign(rec.iface);
        first = false;
      } else if (rec.iface != channel) {
        second.assign(rec.iface);
        second_at_line = in.line_number(0);
        break;
      }
      out.write(rec.timestamp_us, rec.frame);
    }
    if (!out.close()) {
      std::fprintf(stderr, "greenwave-trace: %s: write error\n", path.c_str());
      return 2;
    }
  }
  if (second.empty()) {
    report_error_frames(errors);
    return in.finish() ? 0 : 1;
  }
  // A classic pcap has one interface: a log of several channels is written again as pcapng.
  const std::string& log = logs[0];
  if (log == "-") {
    std::remove(path.c_str());
    std::fprintf(stderr,
                 "greenwave-trace export: <stdin> holds more than one channel (%s, %s): a classic pcap has one "
                 "interface; name the output *.pcapng (one interface per channel)\n",
                 channel.c_str(), second.c_str());
    return 2;
  }
  std::fprintf(stderr,
               "greenwave-trace export: %s holds more than one channel (%s, %s): %s is written as pcapng, one "
               "interface per channel\n",
               log.c_str(), channel.c_str(), second.c_str(), path.c_str());
  return export_pcapng(logs, path, second_at_line);
}

int export_csv(const std::vector<std::string>& logs, const std::string& path) {
  MergedTraceInput in(logs);
  if (!in.ok()) return open_failed(in.error());
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "greenwave-trace: %s: cannot open for writing\n", path.c_str());
    return 2;
  }
  bool ok = true;
  {
    OutBuffer out(f);
    out.put("timestamp,iface,id,extended,rtr,fd,brs,esi,len,data\n");
    TraceLine rec;
    LineKind kind;
    std::size_t source = 0;
    while (in.next(rec, kind, source)) {
      if (kind == LineKind::error) continue;
      const auto& fr = rec.frame;
      out.reserve();
      out.put_time_us(rec.timestamp_us);
      out.put(',');
      out.put(rec.iface);
      out.put(",0x");
      out.put_hex(fr.id, fr.extended ? 8 : 3);
      out.put(fr.extended ? ",1" : ",0");
      out.put(fr.rtr ? ",1" : ",0");
      out.put(fr.fd ? ",1" : ",0");
      out.put((fr.fd_flags & 1) ? ",1" : ",0");
      out.put((fr.fd_flags & 2) ? ",1," : ",0,");
      out.put_uint(fr.len);
      out.put(std::string_view(","));  // not put(char): GCC 12 -O3 cannot bound put_uint's end (-Wstringop-overflow)
      if (!fr.rtr)
        for (std::uint8_t i = 0; i < fr.len; ++i) out.put_hex(fr.data[i], 2);
      out.put('\n');
    }
    ok = out.flush();
  }
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::fprintf(stderr, "greenwave-trace: %s: write error\n", path.c_str());
    return 2;
  }
  return in.finish() ? 0 : 1;
}

}  // namespace gw::tools
