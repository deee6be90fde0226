#include "sim_host/profile/profile_report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "firmware/scheduler/task_table.hpp"

namespace gw::sim {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double num(const json& j, const char* a, const char* b = nullptr) {
  const json* p = &j;
  if (!p->is_object() || !p->contains(a)) return 0.0;
  p = &(*p)[a];
  if (b != nullptr) {
    if (!p->is_object() || !p->contains(b)) return 0.0;
    p = &(*p)[b];
  }
  return p->is_number() ? p->get<double>() : 0.0;
}

struct Ecu {
  std::string name;  // gw01
  json stats;
};

}  // namespace

int profile_command(const std::string& run_dir, std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::path(run_dir) / "ecu";
  if (!fs::is_directory(dir)) {
    err << fmt::format("greenwave profile: {}: no ecu/ folder (a bus run with spawned ECUs writes one)\n", run_dir);
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    err << fmt::format("greenwave profile: {}: no ECU statistics (*.json)\n", dir.string());
    return 2;
  }
  std::vector<Ecu> ecus;
  for (const auto& f : files) {
    std::ifstream in(f);
    json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("tasks")) {
      err << fmt::format("greenwave profile: {}: not an ECU statistics file (greenwave-ecu --stats-json)\n",
                         f.string());
      return 2;
    }
    ecus.push_back({f.stem().string(), std::move(j)});
  }
  // Instructions per release (tools/callgrind_tasks.sh), optional.
  json instr;
  {
    std::ifstream in(fs::path(run_dir) / "instructions.json");
    if (in) instr = json::parse(in, nullptr, false);
    if (instr.is_discarded()) instr = json();
  }

  std::vector<std::string> failures;
  json report = json::object();
  out << fmt::format("{:<5} {:<9} {:>7} {:>8} {:>8} {:>9} {:>8} {:>9} {:>10} {:>7} {:>11} {:>13} {:>13} {:>10} {:>6}\n",
                     "ECU", "task", "count", "p50 us", "p99 us", "max us", "np99 us", "npmax us", "instr/rel",
                     "budget", "ovr own/pre", "miss ls/le/il", "stack B", "RAM B", "heap");
  for (const auto& e : ecus) {
    const json& t = e.stats["tasks"];
    const double ram = num(e.stats, "ram", "ecu_node");
    const double ram_budget = num(e.stats, "ram", "ecu_node_budget");
    const bool has_heap = e.stats.contains("heap");
    const double heap = num(e.stats, "heap", "allocs_after_init");
    if (!has_heap) failures.push_back(fmt::format("{}: no heap count", e.name));
    if (heap > 0)
      failures.push_back(fmt::format("{}: {:.0f} heap allocations after init, first {}", e.name, heap,
                                     e.stats["heap"].value("first_after_init", std::string("?"))));
    if (ram_budget > 0 && ram > ram_budget) failures.push_back(fmt::format("{}: static RAM {:.0f} B > {:.0f} B", e.name, ram, ram_budget));
    for (const auto& spec : gw::fw::kTaskTable) {
      if (!t.contains(spec.name)) {
        failures.push_back(fmt::format("{}: no statistics for task {}", e.name, spec.name));
        continue;
      }
      const json& k = t[spec.name];
      const double overruns = num(k, "overruns");
      const double pre = num(k, "overruns_preempted");
      const double own = overruns - pre;
      const double ls = num(k, "deadline_misses", "late_start");
      const double le = num(k, "deadline_misses", "long_execution");
      const double il = num(k, "deadline_misses", "input_late");
      const double hwm = num(k, "stack_hwm_bytes");
      if (!k.contains("stack_hwm_bytes"))
        failures.push_back(fmt::format("{} {}: stack high-water mark not measured", e.name, spec.name));
      else if (hwm > spec.stack_bytes)
        failures.push_back(fmt::format("{} {}: stack high-water mark {:.0f} B over its {} B budget", e.name, spec.name,
                                       hwm, spec.stack_bytes));
      std::string ins = "-";
      if (instr.is_object() && instr.contains(spec.name) && instr[spec.name].contains("worst_per_release"))
        ins = fmt::format("{:.0f}", instr[spec.name]["worst_per_release"].get<double>());
      out << fmt::format(
          "{:<5} {:<9} {:>7.0f} {:>8.1f} {:>8.1f} {:>9.1f} {:>8.1f} {:>9.1f} {:>10} {:>7} {:>11} {:>13} {:>13} {:>10} {:>6}\n",
          e.name, spec.name, num(k, "count"), num(k, "exec_pct_us", "p50"), num(k, "exec_pct_us", "p99"),
          num(k, "exec_pct_us", "max"), num(k, "exec_clean_pct_us", "p99"), num(k, "exec_clean_pct_us", "max"), ins,
          spec.budget_us, fmt::format("{:.0f}/{:.0f}", own, pre), fmt::format("{:.0f}/{:.0f}/{:.0f}", ls, le, il),
          k.contains("stack_hwm_bytes") ? fmt::format("{:.0f}/{}", hwm, spec.stack_bytes) : std::string("-"),
          spec.id == gw::fw::TaskId::control ? fmt::format("{:.0f}", ram) : "", spec.id == gw::fw::TaskId::control ? fmt::format("{:.0f}", heap) : "");
      if (own > 0)
        failures.push_back(fmt::format("{} {}: {:.0f} overruns of the {} us budget not preempted", e.name, spec.name,
                                       own, spec.budget_us));
      if (le > 0)
        failures.push_back(fmt::format("{} {}: {:.0f} deadline misses by long execution", e.name, spec.name, le));
      report[e.name][spec.name] = {{"p50_us", num(k, "exec_pct_us", "p50")}, {"p99_us", num(k, "exec_pct_us", "p99")},
                                   {"max_us", num(k, "exec_pct_us", "max")},
                                   {"not_preempted_p99_us", num(k, "exec_clean_pct_us", "p99")},
                                   {"not_preempted_max_us", num(k, "exec_clean_pct_us", "max")},
                                   {"budget_us", spec.budget_us}, {"stack_hwm_bytes", hwm}, {"stack_budget_bytes", spec.stack_bytes}, {"overruns_own", own}, {"overruns_preempted", pre},
                                   {"misses", {{"late_start", ls}, {"long_execution", le}, {"input_late", il}}}};
    }
    report[e.name]["ram_bytes"] = ram;
    report[e.name]["heap_allocs_after_init"] = heap;
  }
  // The run's worst control figures over all ECUs, releases not preempted.
  double np99 = 0, npmax = 0, heap_total = 0;
  // The control path inside the ECUs (VehicleState read → SpeedCommand sent: the node's own
  // processing, since a node reads its port at the release) and the CPU load, each the worst
  // ECU's. The host's view below adds the bus and the wait for the release.
  double lat50 = 0, lat99 = 0, latmax = 0, lat_n = 0, load_total = 0;
  std::vector<double> load_task(gw::fw::kTaskCount, 0.0);
  for (const auto& e : ecus) {
    np99 = std::max(np99, num(e.stats["tasks"]["control"], "exec_clean_pct_us", "p99"));
    npmax = std::max(npmax, num(e.stats["tasks"]["control"], "exec_clean_pct_us", "max"));
    heap_total += num(e.stats, "heap", "allocs_after_init");
    const json l = e.stats.value("latency", json::object()).value("vehicle_state_to_speed_command_us", json::object());
    lat50 = std::max(lat50, num(l, "p50"));
    lat99 = std::max(lat99, num(l, "p99"));
    latmax = std::max(latmax, num(l, "max"));
    lat_n += num(l, "count");
    load_total = std::max(load_total, num(e.stats, "cpu_load_pct"));
    for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i)
      load_task[i] = std::max(load_task[i], num(e.stats["tasks"], gw::fw::kTaskTable[i].name, "cpu_load_pct"));
  }
  out << fmt::format("control over {} ECUs, not preempted: worst p99 {:.1f} us, worst max {:.1f} us; heap allocations "
                     "after init {:.0f}\n",
                     ecus.size(), np99, npmax, heap_total);
  out << fmt::format("VehicleState read -> SpeedCommand sent, in the ECUs, over {:.0f} commands: worst p50 {:.1f} us, "
                     "worst p99 {:.1f} us, worst max {:.1f} us\n",
                     lat_n, lat50, lat99, latmax);
  // The host's view of the same path (bus_report.json): VehicleState sent → SpeedCommand received.
  {
    std::ifstream in(fs::path(run_dir) / "bus_report.json");
    json br = in ? json::parse(in, nullptr, false) : json();
    if (br.is_object() && br.contains("latency")) {
      const json& h = br["latency"]["vehicle_state_to_speed_command_us"];
      out << fmt::format("VehicleState sent -> SpeedCommand received, at the host ({} clock), over {:.0f} commands: "
                         "p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us\n",
                         br.value("clock", std::string("?")), num(h, "count"), num(h, "p50"), num(h, "p99"),
                         num(h, "max"));
      report["latency_host_us"] = h;
    }
  }
  out << "CPU load (worst ECU):";
  for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i)
    out << fmt::format(" {} {:.3f} %;", gw::fw::kTaskTable[i].name, load_task[i]);
  out << fmt::format(" total {:.3f} %\n", load_total);
  report["latency_vehicle_state_to_speed_command_us"] = {
      {"commands", lat_n}, {"worst_p50", lat50}, {"worst_p99", lat99}, {"worst_max", latmax}};
  report["cpu_load_pct_worst"] = {{"total", load_total}};
  for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i)
    report["cpu_load_pct_worst"][gw::fw::kTaskTable[i].name] = load_task[i];
  // Static RAM of the linked image by firmware folder (tools/static_ram.py), optional.
  {
    std::ifstream in(fs::path(run_dir) / "static_ram.json");
    json sr = in ? json::parse(in, nullptr, false) : json();
    if (sr.is_object() && sr.contains("groups")) {
      out << "static RAM of the linked greenwave-ecu (nm, per image):";
      for (const auto& [g, v] : sr["groups"].items()) out << fmt::format(" {} {:.0f} B;", g, num(v, "ram"));
      out << fmt::format(" total {:.0f} B\n", num(sr, "total_ram_symbols"));
      report["static_ram"] = sr;
    }
  }
  report["control_not_preempted_worst_p99_us"] = np99;
  report["control_not_preempted_worst_max_us"] = npmax;
  report["failures"] = failures;
  report["pass"] = failures.empty();
  std::ofstream(fs::path(run_dir) / "profile.json") << report.dump(2) << "\n";
  for (const auto& f : failures) out << "  FAIL: " << f << "\n";
  out << (failures.empty() ? "PROFILE PASS" : "PROFILE FAIL")
      << fmt::format(" ({} ECUs against the task table: no overrun that is not preempted, no long-execution miss, "
                     "stack high-water marks within budget, 0 heap allocations after init, static RAM within budget)\n",
                     ecus.size());
  return failures.empty() ? 0 : 1;
}

}  // namespace gw::sim
