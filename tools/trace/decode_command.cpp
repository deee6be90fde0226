#include "tools/trace/decode_command.hpp"

#include <fnmatch.h>
#include <stdlib.h>
#include <strings.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "can_dbc/greenwave_dbc.hpp"
#include "tools/trace/filter_check.hpp"
#include "tools/trace/out_buffer.hpp"
#include "tools/trace/signal_decode.hpp"
#include "tools/trace/trace_input.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;

constexpr std::size_t kNoticeChannels = 8;  // channels named in the "matches none" notice

const char* node_name(gw::dbc::Node n) {
  switch (n) {
    case gw::dbc::Node::host: return "HOST";
    case gw::dbc::Node::ecu: return "ECU";
  }
  return "?";
}

struct Selection {
  bool message[kMessageCount] = {};
  std::vector<bool> signal[kMessageCount];
  SignalFormat fmt[kMessageCount][64];
  std::size_t column[kMessageCount][64] = {};  // CSV column of each selected signal
  std::size_t columns = 0;
  std::size_t name_width = 0;
};

void put_json_string(OutBuffer& out, std::string_view s) {
  out.put('"');
  for (char c : s) {
    if (c == '"' || c == '\\') out.put('\\');
    if (static_cast<unsigned char>(c) < 0x20) {
      out.put("\\u00");
      out.put_hex(static_cast<unsigned char>(c), 2);
      continue;
    }
    out.put(c);
  }
  out.put('"');
}

void put_data_hex(OutBuffer& out, const hal::CanFrame& f) {
  if (f.rtr) return;
  for (std::uint8_t i = 0; i < f.len; ++i) out.put_hex(f.data[i], 2);
}

}  // namespace

bool glob_any(const std::vector<std::string>& globs, const char* name) {
  if (globs.empty()) return true;
  for (const auto& g : globs)
    if (fnmatch(g.c_str(), name, 0) == 0) return true;
  return false;
}

bool filter_matches_message(const FrameFilter& f, int index) {
  if (index < 0) return f.messages.empty() && f.nodes.empty() && f.signals.empty();
  const auto& m = kMessages[index];
  if (!glob_any(f.messages, m.name)) return false;
  if (!f.nodes.empty()) {
    bool ok = false;
    for (const auto& n : f.nodes) ok = ok || strcasecmp(n.c_str(), node_name(m.sender)) == 0;
    if (!ok) return false;
  }
  if (!f.signals.empty()) {
    bool any = false;
    for (std::size_t i = 0; i < m.signal_count; ++i) any = any || glob_any(f.signals, m.signals[i].name);
    if (!any) return false;
  }
  return true;
}

int decode_trace(const std::vector<std::string>& paths, const DecodeOptions& opt, std::FILE* out_file) {
  const std::string name_error = check_filter_names(opt.filter);
  if (!name_error.empty()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", name_error.c_str());
    return 2;
  }
  TraceInput in(paths);
  if (!in.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
    return 2;
  }
  static Selection sel;  // large tables: static
  sel = Selection{};
  for (std::size_t k = 0; k < kMessageCount; ++k) {
    const auto& m = kMessages[k];
    sel.message[k] = filter_matches_message(opt.filter, static_cast<int>(k));
    sel.signal[k].assign(m.signal_count, false);
    if (!sel.message[k]) continue;
    if (std::string_view(m.name).size() > sel.name_width) sel.name_width = std::string_view(m.name).size();
    for (std::size_t i = 0; i < m.signal_count && i < 64; ++i) {
      sel.signal[k][i] = glob_any(opt.filter.signals, m.signals[i].name);
      sel.fmt[k][i] = signal_format(m.signals[i]);
      if (sel.signal[k][i]) sel.column[k][i] = sel.columns++;
    }
  }
  const auto& f = opt.filter;
  const bool any_id_filter = !f.ids.empty();
  const std::uint64_t from_us = f.from_s ? static_cast<std::uint64_t>(*f.from_s * 1e6 + 0.5) : 0;
  const std::uint64_t to_us = f.to_s ? static_cast<std::uint64_t>(*f.to_s * 1e6 + 0.5) : UINT64_MAX;

  OutBuffer out(out_file);
  if (opt.format == DecodeFormat::csv) {
    out.put("timestamp,channel,id,message");
    for (std::size_t k = 0; k < kMessageCount; ++k)
      for (std::size_t i = 0; i < kMessages[k].signal_count; ++i)
        if (sel.signal[k][i]) {
          out.reserve();
          out.put(',');
          out.put(kMessages[k].name);
          out.put('.');
          out.put(kMessages[k].signals[i].name);
        }
    out.put(",data\n");
  }
  std::map<std::string, std::uint64_t> failures;
  std::uint64_t decoded = 0, error_frames = 0;
  std::int64_t raws[64];
  std::vector<char> csv_filled(sel.columns + 1);
  sim::trace::TraceLine rec;
  sim::trace::LineKind kind;
  std::string last_iface;
  bool iface_ok = true;
  std::uint64_t channel_passed = 0;
  std::vector<std::string> other_channels;  // channels --channel left out (the first few), for the notice
  while (in.next(rec, kind)) {
    if (!f.channels.empty()) {
      if (rec.iface != last_iface) {
        last_iface.assign(rec.iface);
        iface_ok = glob_any(f.channels, last_iface.c_str());
        if (!iface_ok && other_channels.size() < kNoticeChannels &&
            std::find(other_channels.begin(), other_channels.end(), last_iface) == other_channels.end())
          other_channels.push_back(last_iface);
      }
      if (!iface_ok) continue;
      ++channel_passed;
    }
    if (rec.timestamp_us < from_us || rec.timestamp_us > to_us) continue;
    const auto& fr = rec.frame;
    if (any_id_filter && f.ids.count(fr.id) == 0) continue;
    out.reserve();
    const bool text = opt.format == DecodeFormat::text;
    const bool csv = opt.format == DecodeFormat::csv;
    auto head = [&](std::string_view message) {
      if (text) {
        out.put('(');
        out.put_time_us(rec.timestamp_us);
        out.put(") ");
        out.put(rec.iface);
        out.put(' ');
        out.put_hex(fr.id, fr.extended ? 8 : 3);
        out.put(' ');
        out.put(message);
      } else if (csv) {
        out.put_time_us(rec.timestamp_us);
        out.put(',');
        out.put(rec.iface);
        out.put(",0x");
        out.put_hex(fr.id, fr.extended ? 8 : 3);
        out.put(',');
        out.put(message);
      } else {
        out.put("{\"t\":");
        out.put_time_us(rec.timestamp_us);
        out.put(",\"channel\":");
        put_json_string(out, rec.iface);
        out.put(",\"id\":\"0x");
        out.put_hex(fr.id, fr.extended ? 8 : 3);
        out.put("\",\"message\":");
        put_json_string(out, message);
      }
    };
    auto tail_raw = [&](const char* what) {
      if (text) {
        out.put(' ');
        out.put(what);
        out.put(' ');
        put_data_hex(out, fr);
        out.put('\n');
      } else if (csv) {
        for (std::size_t c = 0; c < sel.columns; ++c) out.put(',');
        out.put(',');
        put_data_hex(out, fr);
        out.put('\n');
      } else {
        out.put(",\"status\":\"");
        out.put(what);
        out.put("\",\"data\":\"");
        put_data_hex(out, fr);
        out.put("\"}\n");
      }
    };
    if (kind == sim::trace::LineKind::error) {
      if (!f.messages.empty() || !f.nodes.empty() || !f.signals.empty()) continue;
      head("ERRORFRAME");
      tail_raw("error_class");
      ++error_frames;
      continue;
    }
    const int index = fr.extended ? -1 : gw::dbc::find_message_index(fr.id);
    if (index < 0) {
      if (!filter_matches_message(f, -1) || !opt.show_unknown) continue;
      head("?");
      tail_raw("unknown_id");
      ++failures["unknown ID"];
      continue;
    }
    if (!sel.message[index]) continue;
    const auto& m = kMessages[index];
    if (fr.rtr) {
      head(m.name);
      tail_raw("remote_request");
      continue;
    }
    const gw::dbc::Status st = check_frame(m, fr, raws);
    if (st != gw::dbc::Status::ok) {
      head(m.name);
      tail_raw(gw::dbc::to_string(st));
      ++failures[std::string(m.name) + ": " + gw::dbc::to_string(st)];
      continue;
    }
    head(m.name);
    if (text) {
      // Align the first signal after the longest selected message name.
      for (std::size_t p = std::string_view(m.name).size(); p < sel.name_width; ++p) out.put(' ');
      for (std::size_t i = 0; i < m.signal_count; ++i) {
        if (!sel.signal[index][i]) continue;
        const auto& s = m.signals[i];
        out.put(' ');
        out.put(s.name);
        out.put('=');
        put_value(out, s, sel.fmt[index][i], raws[i]);
        if (s.has_value_table) {
          out.put(" (");
          out.put(value_name(s, raws[i]));
          out.put(')');
        } else if (s.unit[0] != '\0') {
          out.put(' ');
          out.put(s.unit);
        }
      }
      out.put('\n');
    } else if (csv) {
      std::size_t col = 0;
      for (std::size_t i = 0; i < m.signal_count; ++i) {
        if (!sel.signal[index][i]) continue;
        const std::size_t c = sel.column[index][i];
        for (; col <= c; ++col) out.put(',');
        put_value(out, m.signals[i], sel.fmt[index][i], raws[i]);
      }
      for (; col <= sel.columns; ++col) out.put(',');
      put_data_hex(out, fr);
      out.put('\n');
    } else {
      out.put(",\"signals\":{");
      bool first = true;
      for (std::size_t i = 0; i < m.signal_count; ++i) {
        if (!sel.signal[index][i]) continue;
        const auto& s = m.signals[i];
        if (!first) out.put(',');
        first = false;
        put_json_string(out, s.name);
        out.put(':');
        put_value(out, s, sel.fmt[index][i], raws[i]);
      }
      out.put('}');
      bool named = false;
      for (std::size_t i = 0; i < m.signal_count; ++i) {
        if (!sel.signal[index][i] || !m.signals[i].has_value_table) continue;
        out.put(named ? "," : ",\"names\":{");
        named = true;
        put_json_string(out, m.signals[i].name);
        out.put(':');
        put_json_string(out, value_name(m.signals[i], raws[i]));
      }
      if (named) out.put('}');
      out.put("}\n");
    }
    ++decoded;
  }
  const bool flushed = out.flush();
  const bool parsed = in.finish();
  std::uint64_t failed = 0;
  for (const auto& [why, n] : failures) {
    std::fprintf(stderr, "%llu frame(s): %s\n", static_cast<unsigned long long>(n), why.c_str());
    failed += n;
  }
  if (error_frames != 0) std::fprintf(stderr, "%llu error frame(s)\n", static_cast<unsigned long long>(error_frames));
  std::fprintf(stderr, "%llu frame(s) decoded\n", static_cast<unsigned long long>(decoded));
  // Valid filters that keep nothing of this trace: say which part left everything out.
  if (decoded == 0 && failed == 0 && error_frames == 0 && in.frames() > 0) {
    if (!f.channels.empty() && channel_passed == 0) {
      std::string globs, seen;
      for (const auto& g : f.channels) globs += (globs.empty() ? "'" : ", '") + g + "'";
      for (const auto& c : other_channels) seen += (seen.empty() ? "" : ", ") + c;
      std::fprintf(stderr, "no frame passed the filters: --channel %s matches none of the trace's channels (%s%s)\n",
                   globs.c_str(), seen.c_str(), other_channels.size() == kNoticeChannels ? ", ..." : "");
    } else {
      std::fprintf(stderr, "no frame passed the filters: %llu frame(s) read, none of the selected channels, IDs, "
                           "messages and time window\n",
                   static_cast<unsigned long long>(in.frames()));
    }
  }
  if (!flushed) {
    std::fprintf(stderr, "greenwave-trace: write error on the output\n");
    return 2;
  }
  return parsed && failed == 0 ? 0 : 1;
}

}  // namespace gw::tools
