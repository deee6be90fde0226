// greenwave-trace: inspect CAN traces (candump text in any of its forms, plain, stdin "-"
// or .gz). docs/trace_inspection.md describes every command and which timestamps a trace
// carries.
//   stats   [--bitrate B] LOG            per channel/message periods, jitter, missing/late, load
//   filter  --id 200[,0x201] LOG          the matching lines, unchanged, to stdout
//   decode  [filters] [--format text|csv|jsonl] LOG
//   e2e     [--quiet] LOG                 E2E audit with the firmware's receiver
//   isotp   LOG                           ISO-TP transfers, trajectory-table headers
//   plot    --signal GLOB -o F.png LOG    signals against time (tools/trace/plot_signals.py)
//   export  --pcap F | --csv F | --asc F [--channels a,b] LOG...   several logs merged by time
//   import  ASC [-o LOG]                  Vector ASC to candump
//   monitor --bus URI [--bus URI ...]     live view (cantools monitor style)
//   record / replay --bus URI LOG         candump / canplayer for any greenwave bus URI
// Malformed lines are reported as FILE:LINE: what, and skipped; the exit status is then 1.
// Bad input (an option's value, an unknown subcommand, a name the DBC lacks, an unwritable
// output) exits 2 before anything is read or written (docs/errors.md).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

#include "can_dbc/greenwave_dbc.hpp"
#include "tools/trace/asc_commands.hpp"
#include "tools/trace/bus_commands.hpp"
#include "tools/trace/decode_command.hpp"
#include "tools/trace/e2e_command.hpp"
#include "tools/trace/export_commands.hpp"
#include "tools/trace/filter_check.hpp"
#include "tools/trace/id_list.hpp"
#include "tools/trace/isotp_command.hpp"
#include "tools/trace/monitor_command.hpp"
#include "tools/trace/out_buffer.hpp"
#include "tools/trace/plot_command.hpp"
#include "tools/trace/stats_command.hpp"
#include "tools/trace/trace_cli_checks.hpp"
#include "tools/trace/trace_input.hpp"

namespace {

using gw::tools::TraceInput;

int open_failed(const TraceInput& in) {
  std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
  return 2;
}

int filter(const std::vector<std::string>& log, const std::set<std::uint32_t>& ids) {
  TraceInput in(log);
  if (!in.ok()) return open_failed(in);
  gw::tools::OutBuffer out(stdout);
  gw::sim::trace::TraceLine rec;
  gw::sim::trace::LineKind kind;
  char line[gw::sim::trace::kMaxCandumpLine];
  while (in.next(rec, kind)) {
    if (kind != gw::sim::trace::LineKind::frame || ids.count(rec.frame.id) == 0) continue;
    out.reserve();
    out.put(std::string_view(line, gw::sim::trace::format_candump_line_to(line, rec.timestamp_us, rec.iface, rec.frame)));
  }
  out.flush();
  return in.finish() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"greenwave-trace: inspection of CAN traces (candump forms, stdin '-', .gz)"};
  using gw::cli::Bound;
  using gw::cli::finite_number;
  app.require_subcommand(1);
  std::string log;                // record / replay
  std::vector<std::string> logs;  // the inspecting commands: one or more traces, read in turn
  const std::string log_help = "traces: candump text (-l/-L or stdout form), '-' for stdin, .gz accepted; several are read in turn";

  gw::tools::StatsOptions so;
  auto* st = app.add_subcommand(
      "stats", "per channel and message: periods vs GenMsgCycleTime, jitter, missing/late/early/duplicate, bus load");
  st->add_option("--bitrate", so.bitrate, "nominal bit rate in bit/s")->capture_default_str()->check(finite_number(Bound::positive));
  so.data_bitrate = gw::dbc::kDataBitrate;  // the DBC's GwDataBitrate
  st->add_option("--data-bitrate", so.data_bitrate, "CAN FD data-phase bit rate (frames with BRS) in bit/s")
      ->capture_default_str()
      ->check(finite_number(Bound::positive));
  st->add_option("--late-tolerance", so.late_tolerance, "a period above (1 + this) x cycle is late")
      ->capture_default_str()
      ->check(gw::tools::finite_in(0.0, 0.5));
  st->add_option("--early-fraction", so.early_fraction, "a period below this x cycle is early")
      ->capture_default_str()
      ->check(gw::tools::finite_in(0.0, 1.0));
  st->add_option("--duplicate-window-ms", so.duplicate_window_ms,
                 "an early frame that repeats the previous frame's payload within this window is a duplicate")
      ->capture_default_str()
      ->check(finite_number(Bound::non_negative));
  st->add_option("--from", so.from_s, "first timestamp [s] (as in the trace)")->check(finite_number(Bound::non_negative));
  st->add_option("--to", so.to_s, "last timestamp [s]")->check(finite_number(Bound::non_negative));
  st->add_option("log", logs, log_help)->required();

  std::string ids;
  auto* fi = app.add_subcommand("filter", "print the lines of the given IDs (candump -l form)");
  fi->add_option("--id", ids, "comma-separated hexadecimal IDs, with or without 0x: 200,0x1ABCDEF0")->required();
  fi->add_option("log", logs, log_help)->required();

  std::string pcap, csv, asc;
  std::vector<std::string> asc_channels;
  auto* ex = app.add_subcommand("export", "write pcap (LINKTYPE_CAN_SOCKETCAN), CSV or Vector ASC (as log2asc)");
  auto* op = ex->add_option("--pcap", pcap, "output pcap file");
  auto* oc = ex->add_option("--csv", csv, "output CSV file")->excludes(op);
  auto* oa = ex->add_option("--asc", asc, "output ASC file ('-' = stdout)")->excludes(op)->excludes(oc);
  ex->add_option("--channels", asc_channels, "ASC channels 1, 2, ... in this order (default: order of appearance)")
      ->delimiter(',')
      ->needs(oa);
  ex->add_option("log", logs, log_help)->required();

  std::string asc_in, import_out = "-", prefix = "can";
  double base_s = 0;
  auto* im = app.add_subcommand("import", "Vector ASC (a CANalyzer/CANoe log) to a candump -l log");
  im->add_option("asc", asc_in, "ASC file ('-' = stdin, .gz accepted)")->required();
  im->add_option("-o,--out", import_out, "candump log to write ('-' = stdout)")->capture_default_str();
  im->add_option("--prefix", prefix, "interface name of ASC channel N: <prefix><N-1>")->capture_default_str();
  im->add_option("--base", base_s, "seconds added to the ASC times")->check(finite_number(Bound::non_negative));

  gw::tools::DecodeOptions dopt;
  std::string format = "text", dids;
  double from_s = -1, to_s = -1;
  auto* de = app.add_subcommand("decode", "decode frames with the project's DBC");
  de->add_option("--channel", dopt.filter.channels, "interface name glob (repeatable), e.g. 'gw0*'");
  de->add_option("--id", dids, "comma-separated hexadecimal IDs, with or without 0x");
  de->add_option("--message", dopt.filter.messages, "DBC message name glob (repeatable)");
  de->add_option("--signal", dopt.filter.signals, "signal name glob (repeatable): only these signals are printed");
  de->add_option("--node", dopt.filter.nodes, "DBC transmitter (HOST, ECU; repeatable)");
  de->add_option("--from", from_s, "first timestamp [s] (as in the trace)")->check(finite_number(Bound::non_negative));
  de->add_option("--to", to_s, "last timestamp [s]")->check(finite_number(Bound::non_negative));
  de->add_option("--format", format, "text (aligned), csv (one row per frame, one column per signal), jsonl")
      ->check(CLI::IsMember({"text", "csv", "jsonl"}))
      ->capture_default_str();
  de->add_flag("!--no-unknown", dopt.show_unknown, "do not print frames of IDs the DBC lacks (still counted)");
  de->add_option("log", logs, log_help)->required();

  bool e2e_quiet = false;
  auto* e2 = app.add_subcommand("e2e", "audit CRC, counter and data ID of every E2E-protected frame (exit 1 on any fault)");
  e2->add_flag("--quiet", e2e_quiet, "only the totals, not one line per fault");
  e2->add_option("log", logs, log_help)->required();

  auto* tp = app.add_subcommand("isotp", "reassemble ISO-TP transfers (both directions, flow control, timing, table header)");
  tp->add_option("log", logs, log_help)->required();

  gw::tools::DecodeOptions popt;
  std::string plot_out, plot_title;
  auto* pl = app.add_subcommand("plot", "chosen signals against time as PNG/SVG (matplotlib), one line per channel");
  pl->add_option("--signal", popt.filter.signals, "signal name glob (repeatable), e.g. Speed, 'Gap*'")->required();
  pl->add_option("--channel", popt.filter.channels, "interface name glob (repeatable)");
  pl->add_option("--message", popt.filter.messages, "DBC message name glob (repeatable)");
  pl->add_option("--node", popt.filter.nodes, "DBC transmitter (HOST, ECU)");
  pl->add_option("--from", from_s, "first timestamp [s]")->check(finite_number(Bound::non_negative));
  pl->add_option("--to", to_s, "last timestamp [s]")->check(finite_number(Bound::non_negative));
  pl->add_option("--title", plot_title, "figure title");
  pl->add_option("-o,--out", plot_out, "output .png or .svg")->required();
  pl->add_option("log", logs, log_help)->required();

  gw::tools::MonitorOptions mopt;
  auto* mo = app.add_subcommand("monitor", "live view of buses: latest signals, rate and E2E state per message");
  mo->add_option("--bus", mopt.uris, "bus URI (repeatable): ubus:gw01, socketcan:vcan0, ...")->required();
  mo->add_option("--seconds", mopt.seconds, "stop after this long (0: until Ctrl-C)")->check(finite_number(Bound::non_negative));
  mo->add_option("--refresh-ms", mopt.refresh_ms, "redraw interval")->capture_default_str()->check(gw::tools::integer_in(20, 10000));

  std::string uri;
  std::uint64_t max_frames = 0;
  double seconds = 0;
  bool fast = false;
  auto* rc = app.add_subcommand("record", "record a bus (any greenwave URI) into a candump log");
  rc->add_option("--bus", uri, "bus URI: socketcan:vcan0, ubus:gw01, ...")->required();
  rc->add_option("--count", max_frames, "stop after this many frames (0: until Ctrl-C)")->check(gw::cli::decimal_unsigned());
  rc->add_option("--seconds", seconds, "stop after this long (0: until Ctrl-C)")->check(finite_number(Bound::non_negative));
  rc->add_option("log", log, "candump log to write")->required();
  auto* rp = app.add_subcommand("replay", "send a candump log onto a bus (any greenwave URI)");
  rp->add_option("--bus", uri, "bus URI")->required();
  rp->add_flag("--fast", fast, "ignore the log's timing");
  rp->add_option("log", log, "candump log")->required();
  // A first word that is no subcommand: named, with the closest one (CLI11 would only say
  // that a subcommand is required).
  const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
  const bool known = argc > 1 && std::any_of(commands.begin(), commands.end(),
                                             [&](const CLI::App* c) { return c->get_name() == argv[1]; });
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::string names, best;
    std::size_t best_d = SIZE_MAX;
    for (const auto* c : commands) {
      names += (names.empty() ? "" : ", ") + c->get_name();
      const std::size_t d = gw::tools::edit_distance(argv[1], c->get_name());
      if (d < best_d) {
        best_d = d;
        best = c->get_name();
      }
    }
    std::fprintf(stderr, "greenwave-trace: '%s' is not a command (%s); closest: %s\n", argv[1], names.c_str(), best.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // bad input: exit 2, as every greenwave command (docs/errors.md)
  }
  // The time window of stats, decode and plot: its ends in order.
  const char* sub = st->parsed() ? "stats" : de->parsed() ? "decode" : pl->parsed() ? "plot" : nullptr;
  const std::string window_error = st->parsed() ? gw::tools::check_window(so.from_s, so.to_s) : gw::tools::check_window(from_s, to_s);
  if (sub != nullptr && !window_error.empty()) {
    std::fprintf(stderr, "greenwave-trace %s: %s\n", sub, window_error.c_str());
    return 2;
  }
  for (std::size_t i = 0; i < asc_channels.size(); ++i)
    if (std::find(asc_channels.begin(), asc_channels.begin() + static_cast<long>(i), asc_channels[i]) !=
        asc_channels.begin() + static_cast<long>(i)) {
      std::fprintf(stderr, "greenwave-trace export: --channels names %s twice\n", asc_channels[i].c_str());
      return 2;
    }
  if (rc->parsed()) return gw::tools::record_bus(uri, log, max_frames, seconds);
  if (mo->parsed()) return gw::tools::monitor_buses(mopt);
  if (rp->parsed()) return gw::tools::replay_log(log, uri, fast);
  try {
    if (st->parsed()) return gw::tools::trace_stats(logs, so);
    if (e2->parsed()) return gw::tools::trace_e2e(logs, e2e_quiet);
    if (tp->parsed()) return gw::tools::trace_isotp(logs);
    if (fi->parsed()) {
      std::string error;
      const auto set = gw::tools::parse_id_list(ids, error);
      if (!set) {
        std::fprintf(stderr, "greenwave-trace filter: --id: %s\n", error.c_str());
        return 2;
      }
      return filter(logs, *set);
    }
    if (de->parsed()) {
      if (!dids.empty()) {
        std::string error;
        const auto set = gw::tools::parse_id_list(dids, error);
        if (!set) {
          std::fprintf(stderr, "greenwave-trace decode: --id: %s\n", error.c_str());
          return 2;
        }
        dopt.filter.ids = *set;
      }
      if (from_s >= 0) dopt.filter.from_s = from_s;
      if (to_s >= 0) dopt.filter.to_s = to_s;
      dopt.format = format == "csv" ? gw::tools::DecodeFormat::csv
                    : format == "jsonl" ? gw::tools::DecodeFormat::jsonl
                                        : gw::tools::DecodeFormat::text;
      return gw::tools::decode_trace(logs, dopt);
    }
    if (im->parsed()) return gw::tools::import_asc(asc_in, import_out, prefix, base_s);
    if (!asc.empty()) return gw::tools::export_asc(logs, asc, asc_channels);
    if (pl->parsed()) {
      if (from_s >= 0) popt.filter.from_s = from_s;
      if (to_s >= 0) popt.filter.to_s = to_s;
      return gw::tools::plot_signals(logs, popt, plot_out, plot_title);
    }
    if (!pcap.empty()) return gw::tools::export_pcap(logs, pcap);
    if (!csv.empty()) return gw::tools::export_csv(logs, csv);
    std::fprintf(stderr, "greenwave-trace export: give --pcap <file>, --csv <file> or --asc <file>\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "greenwave-trace: %s\n", e.what());
    return 2;
  }
}
