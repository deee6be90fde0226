#include "sim_host/scenario/toml_reader.hpp"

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
}  // namespace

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
  if (!n) fail(key, "missing required number");
  if (auto v = n->value_exact<double>()) return *v;
  if (auto i = n->value_exact<int64_t>()) return static_cast<double>(*i);
  fail_at(*n, key, fmt::format("expected a number, got {}", type_name(*n)));
}

double TomlTableReader::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : (seen_.insert(key), fallback);
}

std::string TomlTableReader::string(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required string");
  if (auto v = n->value_exact<std::string>()) return *v;
  fail_at(*n, key, fmt::format("expected a string, got {}", type_name(*n)));
}

std::string TomlTableReader::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : (seen_.insert(key), fallback);
}

const toml::table& TomlTableReader::table(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required table");
  if (const auto* t = n->as_table()) return *t;
  fail_at(*n, key, fmt::format("expected a table, got {}", type_name(*n)));
}

const toml::array& TomlTableReader::array(const std::string& key) const {
  const auto* n = find(key);
  if (!n) fail(key, "missing required array");
  if (const auto* a = n->as_array()) return *a;
  fail_at(*n, key, fmt::format("expected an array, got {}", type_name(*n)));
}

TomlTableReader TomlTableReader::sub(const std::string& key) const {
  return TomlTableReader(table(key), source_, dotted(key));
}

void TomlTableReader::reject_unknown_keys() const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (!seen_.count(key)) fail_at(v, key, "unknown key");
  }
}

}  // namespace gw::sim
