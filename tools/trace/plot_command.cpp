#include "tools/trace/plot_command.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "can_dbc/greenwave_dbc.hpp"
#include "tools/trace/filter_check.hpp"
#include "tools/trace/trace_cli_checks.hpp"

namespace gw::tools {

namespace {

std::string json_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      q += b;
      continue;
    }
    q += c;
  }
  return q + "\"";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A temporary file: its path, or "" (errno set).
std::string make_temp(const char* pattern, std::FILE*& f) {
  std::string path = pattern;
  const int fd = mkstemp(path.data());
  f = fd >= 0 ? fdopen(fd, "w") : nullptr;
  return f != nullptr ? path : std::string();
}

}  // namespace

std::vector<PlotColumn> plot_columns(const FrameFilter& f) {
  std::vector<PlotColumn> out;
  for (std::size_t k = 0; k < gw::dbc::kMessageCount; ++k) {
    const auto& m = gw::dbc::kMessages[k];
    if (!filter_matches_message(f, static_cast<int>(k))) continue;
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const auto& s = m.signals[i];
      if (!glob_any(f.signals, s.name)) continue;
      PlotColumn c{std::string(m.name) + "." + s.name, s.unit, {}};
      for (std::size_t v = 0; v < s.value_count; ++v)
        c.names.emplace_back(static_cast<double>(s.values[v].raw) * s.factor + s.offset, s.values[v].name);
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::string plot_columns_json(const std::vector<PlotColumn>& columns) {
  std::string j = "{";
  for (const auto& c : columns) {
    if (j.size() > 1) j += ",";
    j += json_string(c.name) + ":{\"unit\":" + json_string(c.unit) + ",\"values\":[";
    for (std::size_t v = 0; v < c.names.size(); ++v)
      j += (v ? ",[" : "[") + number_text(c.names[v].first) + "," + json_string(c.names[v].second) + "]";
    j += "]}";
  }
  return j + "}\n";
}

int plot_signals(const std::vector<std::string>& paths, DecodeOptions opt, const std::string& out, const std::string& title) {
  if (!(out.size() > 4 && (out.compare(out.size() - 4, 4, ".png") == 0 || out.compare(out.size() - 4, 4, ".svg") == 0))) {
    std::fprintf(stderr, "greenwave-trace plot: -o %s: the output must end in .png or .svg\n", out.c_str());
    return 2;
  }
  const std::string name_error = check_filter_names(opt.filter);
  if (!name_error.empty()) {
    std::fprintf(stderr, "greenwave-trace plot: %s\n", name_error.c_str());
    return 2;
  }
  // The output is opened (created if need be) before any work, so an unwritable path is
  // refused with the system's reason, not after the decode by a Python traceback.
  struct stat st{};
  const bool existed = ::stat(out.c_str(), &st) == 0;
  if (existed && S_ISDIR(st.st_mode)) {
    std::fprintf(stderr, "greenwave-trace plot: -o %s: is a directory\n", out.c_str());
    return 2;
  }
  const int probe = ::open(out.c_str(), O_WRONLY | O_CREAT, 0666);
  if (probe < 0) {
    std::fprintf(stderr, "greenwave-trace plot: -o %s: cannot write: %s\n", out.c_str(), std::strerror(errno));
    return 2;
  }
  ::close(probe);
  auto drop_output = [&] {
    if (!existed) std::remove(out.c_str());
  };
  std::FILE* csv = nullptr;
  std::FILE* meta = nullptr;
  const std::string csv_path = make_temp("/tmp/greenwave-plot-XXXXXX", csv);
  const std::string meta_path = csv_path.empty() ? std::string() : make_temp("/tmp/greenwave-plot-meta-XXXXXX", meta);
  if (meta_path.empty()) {
    std::fprintf(stderr, "greenwave-trace plot: cannot create a temporary file in /tmp: %s\n", std::strerror(errno));
    if (csv != nullptr) {
      std::fclose(csv);
      std::remove(csv_path.c_str());
    }
    drop_output();
    return 2;
  }
  const std::string columns = plot_columns_json(plot_columns(opt.filter));
  const bool meta_ok = std::fputs(columns.c_str(), meta) >= 0;
  const bool meta_closed = std::fclose(meta) == 0;
  opt.format = DecodeFormat::csv;
  opt.show_unknown = false;
  const int rc = meta_ok && meta_closed ? decode_trace(paths, opt, csv) : 2;
  std::fclose(csv);
  auto cleanup = [&] {
    std::remove(csv_path.c_str());
    std::remove(meta_path.c_str());
  };
  if (rc == 2) {
    cleanup();
    drop_output();
    return 2;
  }
  const std::string cmd = std::string("/usr/bin/python3 ") + GW_PLOT_SCRIPT + " " + shell_quote(csv_path) + " " +
                          shell_quote(out) + " --columns " + shell_quote(meta_path) +
                          (title.empty() ? "" : " --title " + shell_quote(title));
  const int status = std::system(cmd.c_str());
  cleanup();
  const int script_rc = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (script_rc == 0) return rc;
  drop_output();
  // The script says why in one line for 1 (nothing to draw) and 2 (the output cannot be written).
  if (script_rc == 1 || script_rc == 2) return script_rc;
  std::fprintf(stderr, "greenwave-trace plot: the plot script %s failed (status %d)\n", GW_PLOT_SCRIPT, status);
  return 1;
}

}  // namespace gw::tools
