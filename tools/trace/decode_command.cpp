#include "tools/trace/decode_command.hpp"

#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/trace/candump_reader.hpp"

namespace gw::tools {

namespace {
const char* status_text(gw::dbc::Status s) {
  switch (s) {
    case gw::dbc::Status::kOk: return "ok";
    case gw::dbc::Status::kWrongDlc: return "wrong DLC";
    case gw::dbc::Status::kOutOfRange: return "out of range";
    case gw::dbc::Status::kUnknownId: return "unknown ID";
    default: return "undecodable";
  }
}
}  // namespace

int decode_trace(std::istream& in, std::ostream& out, std::ostream& err) {
  gw::sim::trace::CandumpReader reader(in);
  gw::sim::trace::CandumpRecord rec;
  std::map<std::string, unsigned long> failures;
  unsigned long decoded = 0;
  double values[64];
  char head[96];
  while (reader.next(rec)) {
    const auto& f = rec.frame;
    std::snprintf(head, sizeof head, "(%llu.%06llu) %s %03X", static_cast<unsigned long long>(rec.timestamp_us / 1000000),
                  static_cast<unsigned long long>(rec.timestamp_us % 1000000), rec.iface.c_str(), f.id);
    const int index = f.extended ? -1 : gw::dbc::find_message_index(f.id);
    if (index < 0) {
      out << head << " ? unknown ID\n";
      ++failures["unknown ID"];
      continue;
    }
    const auto& msg = gw::dbc::kMessages[index];
    const auto st = gw::dbc::unpack_physical(f.id, f.data, f.len, values, 64);
    if (st != gw::dbc::Status::kOk) {
      out << head << ' ' << msg.name << " ! " << status_text(st) << '\n';
      ++failures[status_text(st)];
      continue;
    }
    out << head << ' ' << msg.name;
    for (std::size_t i = 0; i < msg.signal_count; ++i) {
      char v[64];
      std::snprintf(v, sizeof v, "%.10g", values[i]);
      out << ' ' << msg.signals[i].name << '=' << v;
      if (msg.signals[i].unit[0] != '\0') out << msg.signals[i].unit;
    }
    out << '\n';
    ++decoded;
  }
  for (const auto& e : reader.errors()) err << "line " << e.line << ": " << e.message << '\n';
  unsigned long failed = 0;
  for (const auto& [why, n] : failures) {
    err << n << " frame(s): " << why << '\n';
    failed += n;
  }
  err << decoded << " frame(s) decoded\n";
  return failed == 0 && reader.malformed() == 0 ? 0 : 1;
}

}  // namespace gw::tools
