#include "sim_host/scenario/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "sim_host/scenario/scenario_loader.hpp"

namespace gw::sim {

namespace {
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}
// Levenshtein distance, for "did you mean" hints on short key names.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// A name close enough to `key` to be a typo of it (at most a third of its letters differ).
bool looks_like_typo(const std::string& key, const std::string& other) {
  return key != other && edit_distance(key, other) <= std::max<std::size_t>(1, key.size() / 3);
}

}  // namespace

std::string TomlTableReader::typo_hint_for_missing(const std::string& key) const {
  for (const auto& [k, v] : table_) {
    const std::string present(k.str());
    if (!seen_.count(present) && looks_like_typo(key, present))
      return fmt::format(" (line {} has the unknown key '{}': a typo of '{}'?)", v.source().begin.line, present, key);
  }
  return "";
}

TomlTableReader::TomlTableReader(const toml::table& table, std::string source, std::string prefix)
    : table_(table), source_(std::move(source)), prefix_(std::move(prefix)) {}

const toml::node* TomlTableReader::find(const std::string& key) const {
  seen_.insert(key);
  return table_.get(key);
}

bool TomlTableReader::has(const std::string& key) const { return table_.get(key) != nullptr; }

void TomlTableReader::fail(const std::string& key, const std::string& what) const {
  const auto line = table_.source().begin.line;
  throw ScenarioError(fmt::format("{}:{}: {}: {}", source_, line, dotted(key), what));
}

void TomlTableReader::fail_at(const toml::node& node, const std::string& key, const std::string& what) const {
  throw ScenarioError(fmt::format("{}:{}: {}: {}", source_, node.source().begin.line, dotted(key), what));
}

void TomlTableReader::require(bool ok, const std::string& key, const std::string& what) const {
  if (ok) return;
  if (const auto* n = table_.get(key)) fail_at(*n, key, what);
  fail(key, what);
}

double TomlTableReader::number(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required number" + typo_hint_for_missing(key));
  if (auto v = n->value_exact<double>()) {
    if (!std::isfinite(*v)) fail_at(*n, key, fmt::format("must be a finite number, not {}", *v));
    return *v;
  }
  if (auto i = n->value_exact<int64_t>()) return static_cast<double>(*i);
  fail_at(*n, key, fmt::format("expected a number, got {}", type_name(*n)));
}

double TomlTableReader::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : (seen_.insert(key), fallback);
}

std::string TomlTableReader::string(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required string" + typo_hint_for_missing(key));
  if (auto v = n->value_exact<std::string>()) return *v;
  fail_at(*n, key, fmt::format("expected a string, got {}", type_name(*n)));
}

std::string TomlTableReader::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : (seen_.insert(key), fallback);
}

const toml::table& TomlTableReader::table(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required table" + typo_hint_for_missing(key));
  if (const auto* t = n->as_table()) return *t;
  fail_at(*n, key, fmt::format("expected a table, got {}", type_name(*n)));
}

const toml::array& TomlTableReader::array(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required array" + typo_hint_for_missing(key));
  if (const auto* a = n->as_array()) return *a;
  fail_at(*n, key, fmt::format("expected an array, got {}", type_name(*n)));
}

TomlTableReader TomlTableReader::sub(const std::string& key) const {
  return TomlTableReader(table(key), source_, dotted(key));
}

void TomlTableReader::reject_unknown_keys() const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (seen_.count(key)) continue;
    std::string hint;
    for (const auto& known : seen_)
      if (!table_.get(known) && looks_like_typo(known, key)) hint = fmt::format(" (did you mean '{}'?)", known);
    fail_at(v, key, "unknown key" + hint);
  }
}

}  // namespace gw::sim
