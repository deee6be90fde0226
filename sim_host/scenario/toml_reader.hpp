// Strict, typed access to a toml++ table: every key read is remembered so that unknown keys
// can be reported, and every failure names file, line and the dotted key.
#pragma once

#include <set>
#include <string>

#include <toml++/toml.h>

namespace gw::sim {

class TomlTableReader {
 public:
  TomlTableReader(const toml::table& table, std::string source, std::string prefix);

  double number(const std::string& key) const;                 // required
  double number_or(const std::string& key, double fallback) const;
  std::string string(const std::string& key) const;            // required
  std::string string_or(const std::string& key, const std::string& fallback) const;
  bool has(const std::string& key) const;
  const toml::table& table(const std::string& key) const;      // required sub-table
  const toml::array& array(const std::string& key) const;      // required array
  TomlTableReader sub(const std::string& key) const;           // reader of a sub-table
  // Throws for every key present in the table that was never asked for.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] void fail_at(const toml::node& node, const std::string& key, const std::string& what) const;
  // Checks a value against a range (inclusive unless stated) and reports it.
  void require(bool ok, const std::string& key, const std::string& what) const;

  const std::string& source() const { return source_; }
  std::string dotted(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const toml::table& raw() const { return table_; }

 private:
  const toml::node* find(const std::string& key) const;
  // " (line N has the unknown key 'lenght_m': a typo of 'length_m'?)" or "".
  std::string typo_hint_for_missing(const std::string& key) const;
  const toml::table& table_;
  std::string source_;
  std::string prefix_;
  mutable std::set<std::string> seen_;
};

}  // namespace gw::sim
