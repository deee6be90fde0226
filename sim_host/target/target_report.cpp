#include "sim_host/target/target_report.hpp"

#include <cstdint>
#include <map>

#include "firmware/scheduler/task_table.hpp"
#include "sim_host/target/console_lines.hpp"

namespace gw::sim {

namespace {

using Fields = std::map<std::string, std::string>;

std::uint64_t num(const Fields& f, const char* key) {
  const auto it = f.find(key);
  return it == f.end() ? 0 : std::stoull(it->second);
}

}  // namespace

nlohmann::json target_stats_json(const std::string& console, int icount_shift, std::string& why) {
  if (console.find("ecu-image done") == std::string::npos) {
    const auto fault = console.find("fault ");
    why = fault != std::string::npos ? console.substr(fault, console.find('\n', fault) - fault)
                                     : "the target's console has no report (it did not reach the host's Stop)";
    return nullptr;
  }
  const double ns_per_instr = static_cast<double>(std::uint64_t{1} << icount_shift);
  const double us_at_target = kTargetCpi / kTargetCoreHz * 1e6;  // µs per instruction at the stated clock
  nlohmann::json tasks = nlohmann::json::object();
  nlohmann::json instr = nlohmann::json::object();
  for (const auto& spec : gw::fw::kTaskTable) {
    const Fields t = console_pairs(console, std::string("task ") + spec.name);
    if (t.empty()) continue;
    auto us = [&](const char* k) { return static_cast<double>(num(t, k)) / 1e3; };
    auto ins = [&](const char* k) { return static_cast<double>(num(t, k)) / ns_per_instr; };
    tasks[spec.name] = {
        {"count", num(t, "count")},
        {"exec_us", {{"min", us("min_ns")}, {"mean", us("mean_ns")}, {"max", us("max_ns")}}},
        {"budget_us", spec.budget_us},
        {"overruns", num(t, "overruns")},
        {"overruns_preempted", num(t, "overruns_preempted")},
        {"preempted", num(t, "preempted")},
        {"exec_pct_us", {{"p50", us("p50_ns")}, {"p90", us("p90_ns")}, {"p99", us("p99_ns")}, {"p99.9", us("p999_ns")}, {"max", us("max_ns")}}},
        {"exec_clean_pct_us", {{"p50", us("clean_p50_ns")}, {"p99", us("clean_p99_ns")}, {"max", us("clean_max_ns")}}},
        {"total_exec_us", us("total_ns")},
        {"stack_hwm_bytes", num(t, "stack_hwm")},
        {"stack_budget_bytes", spec.stack_bytes},
    };
    instr[spec.name] = {{"min", ins("min_ns")}, {"p50", ins("p50_ns")}, {"p99", ins("p99_ns")}, {"max", ins("max_ns")},
                        {"max_us_at_target_clock", ins("max_ns") * us_at_target},
                        {"p99_us_at_target_clock", ins("p99_ns") * us_at_target},
                        {"budget_us", spec.budget_us}};
  }
  const Fields c = console_pairs(console, "counters");
  const Fields d = console_pairs(console, "drops");
  const Fields s = console_pairs(console, "secoc");
  // "ecu-image node K ram ecu_node N ecu_node_budget N ecu_app N": the node number first.
  auto ram = [&](const char* key) {
    const std::string v = console_field(console, "ecu-image node", key);
    return v.empty() ? std::uint64_t{0} : std::stoull(v);
  };
  nlohmann::json counters = nlohmann::json::object();
  for (const auto& [k, v] : c) counters[k] = std::stoull(v);
  nlohmann::json by_reason = nlohmann::json::object();
  for (const auto& [k, v] : d) by_reason[k] = std::stoull(v);
  counters["rx_drops_by_reason"] = by_reason;
  nlohmann::json secoc = nlohmann::json::object();
  for (const auto& [k, v] : s) secoc[k] = std::stoull(v);
  secoc["enabled"] = num(s, "enabled") == 1;
  return {
      {"tasks", tasks},
      {"counters", counters},
      {"secoc", secoc},
      {"ram", {{"ecu_node", ram("ecu_node")}, {"ecu_node_budget", ram("ecu_node_budget")}, {"ecu_app", ram("ecu_app")}}},
      {"target",
       {{"board", "mps2-an500 (Cortex-M7), QEMU"},
        {"icount_shift", icount_shift},
        {"instructions_per_release", instr},
        {"core_hz", kTargetCoreHz},
        {"cpi", kTargetCpi}}},
  };
}

}  // namespace gw::sim
