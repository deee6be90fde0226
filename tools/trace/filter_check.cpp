#include "tools/trace/filter_check.hpp"

#include <fnmatch.h>
#include <strings.h>

#include <algorithm>
#include <cctype>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::tools {

namespace {

using gw::dbc::kMessageCount;
using gw::dbc::kMessages;

constexpr const char* kNodes[] = {"HOST", "ECU"};  // the DBC's BU_, as decode's --node compares them

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// The literal part of a glob: its metacharacters dropped.
std::string literal(std::string_view glob) {
  std::string s;
  for (char c : glob)
    if (c != '*' && c != '?' && c != '[' && c != ']') s += c;
  return s;
}

// How far a glob is from a name: the literal part against the name, and against the name's
// prefix when the glob ends in '*' ("VehicleSt*" is 0 from "VehicleState").
std::size_t distance(std::string_view glob, std::string_view name) {
  const std::string lit = literal(glob);
  std::size_t d = edit_distance(lit, name);
  if (!glob.empty() && glob.back() == '*') d = std::min(d, edit_distance(lit, name.substr(0, std::min(name.size(), lit.size()))));
  return d;
}

template <class Names>
std::string closest(std::string_view glob, const Names& names) {
  std::string best;
  std::size_t best_d = SIZE_MAX;
  for (const auto& n : names) {
    const std::size_t d = distance(glob, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

bool glob_matches(const std::string& glob, const char* name) { return fnmatch(glob.c_str(), name, 0) == 0; }

const char* node_of(const gw::dbc::MessageInfo& m) { return m.sender == gw::dbc::Node::host ? "HOST" : "ECU"; }

// The message passes the message, node and ID parts of the filter (not the signal part).
bool kept_without_signals(const FrameFilter& f, const gw::dbc::MessageInfo& m) {
  if (!glob_any(f.messages, m.name)) return false;
  if (!f.ids.empty() && f.ids.count(m.id) == 0) return false;
  if (f.nodes.empty()) return true;
  for (const auto& n : f.nodes)
    if (strcasecmp(n.c_str(), node_of(m)) == 0) return true;
  return false;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "--message 'Spat*' --node ECU --id 100", the options that narrow the messages.
std::string message_options(const FrameFilter& f) {
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : " ") + part; };
  for (const auto& m : f.messages) add("--message " + quoted(m));
  for (const auto& n : f.nodes) add("--node " + n);
  if (!f.ids.empty()) {
    std::string ids;
    char b[16];
    for (auto id : f.ids) {
      std::snprintf(b, sizeof b, "%s%X", ids.empty() ? "" : ",", id);
      ids += b;
    }
    add("--id " + ids);
  }
  return s;
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string check_filter_names(const FrameFilter& f) {
  for (const auto& n : f.nodes) {
    bool known = false;
    for (const char* k : kNodes) known = known || strcasecmp(n.c_str(), k) == 0;
    if (!known)
      return "--node " + quoted(n) + ": not a DBC node (the transmitters are HOST and ECU); closest: " +
             closest(n, std::vector<std::string>(std::begin(kNodes), std::end(kNodes)));
  }
  std::vector<std::string> message_names;
  for (std::size_t k = 0; k < kMessageCount; ++k) message_names.emplace_back(kMessages[k].name);
  for (const auto& g : f.messages) {
    bool any = false;
    for (std::size_t k = 0; k < kMessageCount && !any; ++k) any = glob_matches(g, kMessages[k].name);
    if (!any) return "--message " + quoted(g) + ": matches no message of the DBC; closest: " + closest(g, message_names);
  }
  bool kept_any = false;
  for (std::size_t k = 0; k < kMessageCount; ++k) kept_any = kept_any || kept_without_signals(f, kMessages[k]);
  // An --id alone may name IDs the DBC lacks (their frames are printed raw).
  const bool narrowed = !f.messages.empty() || !f.nodes.empty() || !f.signals.empty();
  if (!kept_any && narrowed)
    return message_options(f) + ": no DBC message passes these filters together";
  std::vector<std::string> signal_names;
  for (std::size_t k = 0; k < kMessageCount; ++k)
    for (std::size_t i = 0; i < kMessages[k].signal_count; ++i) {
      const std::string s = kMessages[k].signals[i].name;
      if (std::find(signal_names.begin(), signal_names.end(), s) == signal_names.end()) signal_names.push_back(s);
    }
  for (const auto& g : f.signals) {
    bool in_kept = false;
    std::vector<std::string> elsewhere;  // Message.Signal of matches the other filters exclude
    for (std::size_t k = 0; k < kMessageCount; ++k) {
      const auto& m = kMessages[k];
      const bool kept = kept_without_signals(f, m);
      for (std::size_t i = 0; i < m.signal_count; ++i) {
        if (!glob_matches(g, m.signals[i].name)) continue;
        if (kept) in_kept = true;
        else if (elsewhere.size() < 3) elsewhere.push_back(std::string(m.name) + "." + m.signals[i].name);
      }
    }
    if (in_kept) continue;
    if (elsewhere.empty())
      return "--signal " + quoted(g) + ": matches no signal of the DBC; closest: " + closest(g, signal_names);
    std::string list;
    for (const auto& e : elsewhere) list += (list.empty() ? "" : ", ") + e;
    return "--signal " + quoted(g) + ": matches no signal of the messages " + message_options(f) + " keeps; it matches " +
           list + (elsewhere.size() == 3 ? ", ..." : "");
  }
  return {};
}

}  // namespace gw::tools
