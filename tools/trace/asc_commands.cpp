#include "tools/trace/asc_commands.hpp"

#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>

#include "sim_host/trace/line_source.hpp"
#include "sim_host/trace/trace_line.hpp"
#include "tools/trace/merged_input.hpp"
#include "tools/trace/out_buffer.hpp"
#include "tools/trace/trace_input.hpp"

namespace gw::tools {

namespace {

// CAN FD DLC of a payload length (ISO 11898-1:2015 table 5).
unsigned fd_dlc(unsigned len) {
  static constexpr unsigned kLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (unsigned d = 0; d < 16; ++d)
    if (kLens[d] >= len) return d;
  return 15;
}
unsigned fd_len(unsigned dlc) {
  static constexpr unsigned kLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  return dlc < 16 ? kLens[dlc] : 64;
}

}  // namespace

int export_asc(const std::vector<std::string>& logs, const std::string& out_path, const std::vector<std::string>& channels) {
  MergedTraceInput in(logs);
  if (!in.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", in.error().c_str());
    return 2;
  }
  std::FILE* f = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "greenwave-trace: %s: cannot open for writing\n", out_path.c_str());
    return 2;
  }
  // Channel numbers: --channels in its order; otherwise the order in which the merged timeline
  // first shows each channel (for several logs, the channel each log starts with is numbered
  // before the first line, so the header can list it).
  std::map<std::string, int, std::less<>> devno;
  const bool fixed = !channels.empty();
  const bool several = logs.size() > 1;
  std::vector<std::string> known = fixed ? channels : several ? in.pending_channels() : std::vector<std::string>{};
  for (const auto& c : known) devno.emplace(c, static_cast<int>(devno.size()) + 1);
  bool ok = true, banner = true;
  std::uint64_t start_us = 0;
  {
    OutBuffer out(f);
    sim::trace::TraceLine rec;
    sim::trace::LineKind kind;
    std::size_t source = 0;
    char line[512];
    while (in.next(rec, kind, source)) {
      if (banner) {
        banner = false;
        start_us = rec.timestamp_us;
        const std::time_t t = static_cast<std::time_t>(start_us / 1000000ULL);
        out.put("date ");
        out.put(std::ctime(&t));  // as log2asc: local time, with its own '\n'
        out.put("base hex  timestamps absolute\nno internal events logged\n");
        // log2asc writes no channel names; with several logs the numbers need them.
        if (several)
          for (const auto& c : known) {
            const int n = std::snprintf(line, sizeof line, "// CAN channel %d: %s\n", devno.find(c)->second, c.c_str());
            out.put(std::string_view(line, static_cast<std::size_t>(n)));
          }
      }
      auto it = devno.find(rec.iface);
      if (it == devno.end()) {
        if (fixed) continue;
        it = devno.emplace(std::string(rec.iface), static_cast<int>(devno.size()) + 1).first;
        if (several) {
          const int n = std::snprintf(line, sizeof line, "// CAN channel %d: %.*s\n", it->second,
                                      static_cast<int>(rec.iface.size()), rec.iface.data());
          out.reserve();
          out.put(std::string_view(line, static_cast<std::size_t>(n)));
        }
      }
      const int dev = it->second;
      const std::uint64_t rel = rec.timestamp_us >= start_us ? rec.timestamp_us - start_us : 0;
      int n = std::snprintf(line, sizeof line, "%4llu.%06llu ", static_cast<unsigned long long>(rel / 1000000ULL),
                            static_cast<unsigned long long>(rel % 1000000ULL));
      out.reserve();
      out.put(std::string_view(line, static_cast<std::size_t>(n)));
      const auto& fr = rec.frame;
      char id[12];
      std::snprintf(id, sizeof id, "%X%c", fr.id, fr.extended ? 'x' : ' ');
      if (kind == sim::trace::LineKind::error) {
        n = std::snprintf(line, sizeof line, "%-2d ErrorFrame\n", dev);
        out.put(std::string_view(line, static_cast<std::size_t>(n)));
        continue;
      }
      if (!fr.fd) {
        n = std::snprintf(line, sizeof line, "%-2d %-15s %-4s %c %X", dev, id, "Rx", fr.rtr ? 'r' : 'd', fr.len);
        out.put(std::string_view(line, static_cast<std::size_t>(n)));
        if (!fr.rtr)
          for (std::uint8_t i = 0; i < fr.len; ++i) {
            out.put(' ');
            out.put_hex(fr.data[i], 2);
          }
        out.put('\n');
        continue;
      }
      const unsigned flags = 0x1000U | ((fr.fd_flags & 1U) ? 0x2000U : 0U) | ((fr.fd_flags & 2U) ? 0x4000U : 0U);
      n = std::snprintf(line, sizeof line, "CANFD %3d %-4s %9s                                  %c %c %x %2d", dev, "Rx", id,
                        (fr.fd_flags & 1U) ? '1' : '0', (fr.fd_flags & 2U) ? '1' : '0', fd_dlc(fr.len), fr.len);
      out.put(std::string_view(line, static_cast<std::size_t>(n)));
      for (std::uint8_t i = 0; i < fr.len; ++i) {
        out.put(' ');
        out.put_hex(fr.data[i], 2);
      }
      n = std::snprintf(line, sizeof line, " %8d %4d %8X 0 0 0 0 0\n", 130000, 130, flags);
      out.put(std::string_view(line, static_cast<std::size_t>(n)));
    }
    ok = out.flush();
  }
  if (f != stdout) ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::fprintf(stderr, "greenwave-trace: %s: write error\n", out_path.c_str());
    return 2;
  }
  return in.finish() ? 0 : 1;
}

namespace {

bool hex_byte(const char* s, std::uint8_t& b) {
  unsigned v = 0;
  for (int i = 0; i < 2; ++i) {
    const char c = s[i];
    unsigned d;
    if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
    else return false;
    v = v * 16 + d;
  }
  b = static_cast<std::uint8_t>(v);
  return s[2] == '\0' || s[2] == ' ';
}

// Splits `line` into blank-separated words (in place), at most `max`.
int split(char* line, char** words, int max) {
  int n = 0;
  char* p = line;
  while (*p != '\0' && n < max) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') break;
    words[n++] = p;
    while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r') ++p;
    if (*p != '\0') *p++ = '\0';
  }
  return n;
}

bool parse_id(const char* w, hal::CanFrame& f) {
  std::size_t len = std::strlen(w);
  f.extended = len > 0 && (w[len - 1] == 'x' || w[len - 1] == 'X');
  if (f.extended) --len;
  if (len == 0 || len > 8) return false;
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < len; ++i) {
    const char c = w[i];
    unsigned d;
    if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
    else return false;
    v = v * 16 + d;
  }
  f.id = v;
  return f.extended ? v <= 0x1FFFFFFFU : v <= 0x7FFU;
}

bool parse_time(const char* w, double& t) {
  char* end = nullptr;
  t = std::strtod(w, &end);
  return end != w && *end == '\0' && t >= 0;
}

}  // namespace

int import_asc(const std::string& asc, const std::string& out_path, const std::string& prefix, double base_s) {
  sim::trace::LineSource src(asc);
  if (!src.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", src.error().c_str());
    return 2;
  }
  std::FILE* f = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "greenwave-trace: %s: cannot open for writing\n", out_path.c_str());
    return 2;
  }
  const std::string name = asc == "-" ? "<stdin>" : asc;
  std::uint64_t bad = 0, frames = 0, skipped = 0;
  bool ok = true;
  {
    OutBuffer out(f);
    std::string_view view;
    bool too_long = false;
    char buf[sim::trace::LineSource::kMaxLineBytes + 1];
    char* w[96];
    char cand[sim::trace::kMaxCandumpLine];
    char iface[64];
    const auto base_us = static_cast<std::uint64_t>(base_s * 1e6 + 0.5);
    auto fail = [&](const char* why) {
      if (++bad <= TraceInput::kMaxReported)
        std::fprintf(stderr, "%s:%llu: %s\n", name.c_str(), static_cast<unsigned long long>(src.line_number()), why);
    };
    while (src.next(view, too_long)) {
      if (too_long) {
        fail("line too long");
        continue;
      }
      std::memcpy(buf, view.data(), view.size());
      buf[view.size()] = '\0';
      const int n = split(buf, w, 96);
      if (n == 0) continue;
      double t = 0;
      // Header, comment and event lines: anything that does not start with a time.
      if (!parse_time(w[0], t)) {
        ++skipped;
        continue;
      }
      hal::CanFrame fr;
      int ch = 0;
      if (n >= 3 && std::strcmp(w[1], "CANFD") == 0) {
        // CANFD <ch> <dir> <id> [<name>] <brs> <esi> <dlc> <len> <bytes> ...
        if (n < 8) {
          fail("CANFD line is too short");
          continue;
        }
        ch = std::atoi(w[2]);
        if (!parse_id(w[4], fr)) {
          fail("CANFD line: bad CAN ID");
          continue;
        }
        int k = 5;
        if (!(std::strlen(w[k]) == 1 && (w[k][0] == '0' || w[k][0] == '1'))) ++k;  // symbolic name
        if (k + 3 >= n) {
          fail("CANFD line is too short");
          continue;
        }
        fr.fd = true;
        fr.fd_flags = static_cast<std::uint8_t>((w[k][0] == '1' ? 1 : 0) | (w[k + 1][0] == '1' ? 2 : 0));
        const unsigned dlc = static_cast<unsigned>(std::strtoul(w[k + 2], nullptr, 16));
        const int len = std::atoi(w[k + 3]);
        if (len < 0 || len > 64 || static_cast<unsigned>(len) != fd_len(dlc) || k + 4 + len > n) {
          fail("CANFD line: DLC, length and data bytes disagree");
          continue;
        }
        bool good = true;
        for (int i = 0; i < len; ++i) good = good && hex_byte(w[k + 4 + i], fr.data[i]);
        if (!good) {
          fail("CANFD line: data byte is not hex");
          continue;
        }
        fr.len = static_cast<std::uint8_t>(len);
      } else if (n >= 3 && std::strcmp(w[2], "ErrorFrame") == 0) {
        ch = std::atoi(w[1]);
        fr.extended = true;
        fr.id = sim::trace::kCanErrFlag;
        fr.len = 8;
      } else if (n >= 5) {
        // <ch> <id> <dir> d <dlc> <bytes> ... | <ch> <id> <dir> r [<dlc>]
        ch = std::atoi(w[1]);
        if (!parse_id(w[2], fr)) {
          fail("bad CAN ID");
          continue;
        }
        const char* kind = w[4];
        if (std::strcmp(kind, "r") == 0) {
          fr.rtr = true;
          fr.len = n > 5 ? static_cast<std::uint8_t>(std::strtoul(w[5], nullptr, 16)) : 0;
          if (fr.len > 8) {
            fail("remote frame DLC above 8");
            continue;
          }
        } else if (std::strcmp(kind, "d") == 0 && n >= 6) {
          const unsigned dlc = static_cast<unsigned>(std::strtoul(w[5], nullptr, 16));
          if (dlc > 8 || 6 + static_cast<int>(dlc) > n) {
            fail("DLC and data bytes disagree");
            continue;
          }
          bool good = true;
          for (unsigned i = 0; i < dlc; ++i) good = good && hex_byte(w[6 + i], fr.data[i]);
          if (!good) {
            fail("data byte is not hex");
            continue;
          }
          fr.len = static_cast<std::uint8_t>(dlc);
        } else {
          ++skipped;  // other events (statistics, markers)
          continue;
        }
      } else {
        ++skipped;
        continue;
      }
      if (ch < 1 || ch > 999) {
        fail("channel number is not 1..999");
        continue;
      }
      std::snprintf(iface, sizeof iface, "%s%d", prefix.c_str(), ch - 1);
      const auto us = base_us + static_cast<std::uint64_t>(t * 1e6 + 0.5);
      // An error frame is written as the 8-digit CAN_ERR_FLAG ID with 8 zero bytes.
      const std::size_t len = sim::trace::format_candump_line_to(cand, us, iface, fr);
      out.reserve();
      out.put(std::string_view(cand, len));
      ++frames;
    }
    ok = out.flush();
  }
  if (f != stdout) ok = std::fclose(f) == 0 && ok;
  std::fprintf(stderr, "%llu frame(s) imported, %llu other line(s) skipped\n", static_cast<unsigned long long>(frames),
               static_cast<unsigned long long>(skipped));
  if (bad > 0) std::fprintf(stderr, "%s: %llu malformed line(s) skipped\n", name.c_str(), static_cast<unsigned long long>(bad));
  if (!ok || !src.ok()) {
    std::fprintf(stderr, "greenwave-trace: %s\n", !src.ok() ? src.error().c_str() : "write error");
    return 2;
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace gw::tools
