// greenwave-trace: inspect candump logs.
//   greenwave-trace stats [--bitrate 500000] <log>     frames, rate and worst-case load per ID
//   greenwave-trace filter --id 0x123[,0x456] <log>    matching lines to stdout
//   greenwave-trace export --pcap out.pcap | --csv out.csv <log>
//   greenwave-trace decode <log>                        every frame decoded with the DBC
//   greenwave-trace record --bus <uri> <log>            candump for any bus URI (ubus:, socketcan:)
//   greenwave-trace replay --bus <uri> <log>            canplayer for any bus URI
// Malformed lines are reported on stderr with their line number and skipped; the exit
// status is 1 if there were any. (DBC decoding plugs in at the record loop: every command
// iterates CandumpRecords, so a decode command is one more subcommand.)
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "sim_host/trace/bus_load.hpp"
#include "sim_host/trace/candump_reader.hpp"
#include "sim_host/trace/pcap_writer.hpp"
#include "tools/trace/bus_commands.hpp"
#include "tools/trace/decode_command.hpp"

namespace {

using gw::sim::trace::CandumpReader;
using gw::sim::trace::CandumpRecord;

int report(const CandumpReader& r) {
  for (const auto& e : r.errors()) std::cerr << "line " << e.line << ": " << e.message << '\n';
  if (r.malformed() > r.errors().size()) std::cerr << "... " << r.malformed() - r.errors().size() << " more\n";
  if (r.malformed() != 0) std::cerr << r.malformed() << " malformed line(s) skipped\n";
  return r.malformed() == 0 ? 0 : 1;
}

std::set<std::uint32_t> parse_ids(const std::string& list) {
  std::set<std::uint32_t> ids;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) ids.insert(static_cast<std::uint32_t>(std::stoul(item, nullptr, 0)));
  return ids;
}

int stats(std::istream& in, double bitrate) {
  CandumpReader reader(in);
  gw::sim::trace::BusLoad load;
  CandumpRecord rec;
  while (reader.next(rec)) load.add(rec.timestamp_us, rec.frame);
  const double d = load.duration_s();
  std::printf("%-10s %10s %10s %10s\n", "id", "frames", "rate_hz", "load_%");
  for (const auto& [key, s] : load.per_id()) {
    char id[16];
    std::snprintf(id, sizeof id, key.first ? "%08X" : "%03X", key.second);
    const double rate = d > 0 ? static_cast<double>(s.frames) / d : 0.0;
    const double pct = d > 0 ? 100.0 * static_cast<double>(s.bits) / (d * bitrate) : 0.0;
    std::printf("%-10s %10llu %10.2f %10.3f\n", id, static_cast<unsigned long long>(s.frames), rate, pct);
  }
  std::printf("total %llu frames over %.6f s, worst-case bus load %.3f %% at %.0f bit/s\n",
              static_cast<unsigned long long>(load.frames()), d, 100.0 * load.load(bitrate), bitrate);
  return report(reader);
}

int filter(std::istream& in, const std::set<std::uint32_t>& ids) {
  CandumpReader reader(in);
  CandumpRecord rec;
  while (reader.next(rec)) {
    if (ids.count(rec.frame.id) != 0) {
      std::cout << gw::sim::trace::format_candump_line(rec.timestamp_us, rec.iface, rec.frame) << '\n';
    }
  }
  return report(reader);
}

int export_pcap(std::istream& in, const std::string& path) {
  gw::sim::trace::PcapWriter out(path);
  if (!out.ok()) {
    std::cerr << out.error() << '\n';
    return 2;
  }
  CandumpReader reader(in);
  CandumpRecord rec;
  while (reader.next(rec)) out.write(rec.timestamp_us, rec.frame);
  out.close();
  return report(reader);
}

int export_csv(std::istream& in, const std::string& path) {
  std::ofstream out(path);
  if (!out) {
    std::cerr << "csv: cannot open " << path << '\n';
    return 2;
  }
  out << "timestamp,iface,id,extended,rtr,fd,brs,esi,len,data\n";
  CandumpReader reader(in);
  CandumpRecord rec;
  while (reader.next(rec)) {
    const auto& f = rec.frame;
    char ts[32], id[16];
    std::snprintf(ts, sizeof ts, "%llu.%06llu", static_cast<unsigned long long>(rec.timestamp_us / 1000000),
                  static_cast<unsigned long long>(rec.timestamp_us % 1000000));
    std::snprintf(id, sizeof id, f.extended ? "0x%08X" : "0x%03X", f.id);
    std::string data;
    for (int i = 0; i < (f.rtr ? 0 : f.len); ++i) {
      char b[3];
      std::snprintf(b, sizeof b, "%02X", f.data[i]);
      data += b;
    }
    out << ts << ',' << rec.iface << ',' << id << ',' << f.extended << ',' << f.rtr << ',' << f.fd << ','
        << ((f.fd_flags & 1) != 0) << ',' << ((f.fd_flags & 2) != 0) << ',' << int(f.len) << ',' << data << '\n';
  }
  return report(reader);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"greenwave-trace: statistics, filtering and export of candump logs"};
  app.require_subcommand(1);
  std::string log;
  double bitrate = 500000;
  auto* st = app.add_subcommand("stats", "frames, rate and worst-case bus load per ID");
  st->add_option("--bitrate", bitrate, "nominal bit rate in bit/s")->capture_default_str();
  st->add_option("log", log, "candump log")->required();
  std::string ids;
  auto* fi = app.add_subcommand("filter", "print the lines of the given IDs");
  fi->add_option("--id", ids, "comma-separated IDs, e.g. 0x123,0x1ABCDEF0")->required();
  fi->add_option("log", log, "candump log")->required();
  std::string pcap, csv;
  auto* ex = app.add_subcommand("export", "write pcap (LINKTYPE_CAN_SOCKETCAN) or CSV");
  auto* op = ex->add_option("--pcap", pcap, "output pcap file");
  ex->add_option("--csv", csv, "output CSV file")->excludes(op);
  ex->add_option("log", log, "candump log")->required();
  auto* de = app.add_subcommand("decode", "decode every frame with the project's DBC");
  de->add_option("log", log, "candump log")->required();
  std::string uri;
  std::uint64_t max_frames = 0;
  double seconds = 0;
  bool fast = false;
  auto* rc = app.add_subcommand("record", "record a bus (any greenwave URI) into a candump log");
  rc->add_option("--bus", uri, "bus URI: socketcan:vcan0, ubus:gw01, ...")->required();
  rc->add_option("--count", max_frames, "stop after this many frames (0: until Ctrl-C)");
  rc->add_option("--seconds", seconds, "stop after this long (0: until Ctrl-C)");
  rc->add_option("log", log, "candump log to write")->required();
  auto* rp = app.add_subcommand("replay", "send a candump log onto a bus (any greenwave URI)");
  rp->add_option("--bus", uri, "bus URI")->required();
  rp->add_flag("--fast", fast, "ignore the log's timing");
  rp->add_option("log", log, "candump log")->required();
  CLI11_PARSE(app, argc, argv);
  if (rc->parsed()) return gw::tools::record_bus(uri, log, max_frames, seconds);
  if (rp->parsed()) return gw::tools::replay_log(log, uri, fast);

  std::ifstream in(log);
  if (!in) {
    std::cerr << "greenwave-trace: cannot open " << log << '\n';
    return 2;
  }
  try {
    if (st->parsed()) return stats(in, bitrate);
    if (de->parsed()) return gw::tools::decode_trace(in, std::cout, std::cerr);
    if (fi->parsed()) return filter(in, parse_ids(ids));
    if (!pcap.empty()) return export_pcap(in, pcap);
    if (!csv.empty()) return export_csv(in, csv);
    std::cerr << "export: give --pcap <file> or --csv <file>\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "greenwave-trace: " << e.what() << '\n';
    return 2;
  }
}
