#include "sim_host/baseline/baseline_command.hpp"

#include <cstdlib>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "sim_host/baseline/baseline_compare.hpp"
#include "sim_host/baseline/sumo_baseline.hpp"
#include "sim_host/baseline/sumo_yellow.hpp"
#include "sim_host/cli/run_command.hpp"
#include "sim_host/results/staged_folder.hpp"
#include "sim_host/results/summary_writer.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/world/sumo_plant.hpp"

namespace gw::sim {

namespace {

// The refusal for an argument the baseline does not take; "" when there is none.
std::string refused(const BaselineOptions& o) {
  for (const auto& a : o.extras) {
    const std::string name = a.substr(0, a.find('='));
    if (o.run_options.count(name) > 0)
      return fmt::format("{} applies to greenwave run, not to greenwave baseline: the baseline has no ECUs, bus, plant "
                         "choice or faults (SUMO's own drivers drive every vehicle on the scenario's SUMO corridor)",
                         name);
    return fmt::format("greenwave baseline takes --scenario, --out, --against and --no-plots, not '{}'", a);
  }
  return {};
}

int run_script(const std::string& cmd, std::ostream& err) {
  std::cout.flush();  // the script writes to the same stdout: keep the order
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(err, "greenwave: plotting failed (results are written; run the command by hand: {})\n", cmd);
    return 1;
  }
  return 0;
}

}  // namespace

int baseline_command(const BaselineOptions& o, std::ostream& out, std::ostream& err) {
  if (const std::string e = refused(o); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  Scenario s;
  try {
    s = load_scenario(o.scenario);
  } catch (const ScenarioError& e) {
    fmt::print(err, "greenwave: scenario error: {}\n", e.what());
    return 2;
  }
  if (s.traffic.any()) {
    fmt::print(err, "greenwave: {}: [traffic] applies to greenwave run --plant sumo; the baseline drives the platoon on "
                    "the empty corridor\n", s.source_path);
    return 2;
  }
  if (const std::string e = bus_section_refusal(s, "greenwave baseline (SUMO's drivers, no ECUs, no bus)"); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  if (const std::string e = yellow_refusal(s, baseline_yellow_s(s, {})); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  if (!o.against.empty())
    if (const std::string e = check_comparable(o.against, s.name); !e.empty()) {
      fmt::print(err, "greenwave: --against {}: {} (give the results folder of a complete greenwave run of {})\n",
                 o.against, e, s.name);
      return 2;
    }
  if (const std::string e = check_out_dir(o.out_dir); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  // Written beside --out and moved into place at the end (sim_host/results/staged_folder.hpp).
  StagedFolder folder;
  if (const std::string e = folder.open(o.out_dir); !e.empty()) {
    fmt::print(err, "greenwave: --out {}: {}\n", o.out_dir, e);
    return 2;
  }
  RunResult r;
  try {
    r = run_sumo_baseline(s, {folder.path() + "/sumo"});
  } catch (const SumoError& e) {
    fmt::print(err, "greenwave: baseline failed: {}\n", e.what());
    return keep_failed_run(folder, "SUMO's files (sumo/) are", err);
  }
  try {
    write_summary_json(r, folder.path() + "/summary.json");
    write_timeseries_csv(r, folder.path() + "/timeseries");
    write_summary_txt(r, folder.path() + "/summary.txt");
  } catch (const std::exception& e) {
    fmt::print(err, "greenwave: the baseline completed but its results could not be written: {}\n", e.what());
    return keep_failed_run(folder, "what was written is", err);
  }
  for (const auto& v : r.vehicles) fmt::print(out, "{}\n", v.decision);
  print_summary(r, out);
  fmt::print(out, "SUMO collision reports (vehicles colliding, summed over steps): {}\n", r.plant_collisions);
  if (!r.complete) {
    fmt::print(err, "greenwave: baseline incomplete: {}\n", r.incomplete_reason);
    return keep_failed_run(folder, "its results (summary.json \"complete\": false), timeseries/ and sumo/ are", err);
  }
  if (const std::string e = folder.commit(); !e.empty()) {
    fmt::print(err, "greenwave: the baseline completed but its results could not be moved into place: {}\n", e);
    return 1;
  }
  fmt::print(out, "results: {}/summary.json, summary.txt, timeseries/, sumo/\n", o.out_dir);
  int rc = 0;
  if (!o.against.empty()) {
    fmt::print(out, "\n");
    rc = print_baseline_comparison(o.against, o.out_dir, out, err);
    if (rc != 0) return rc;
  }
  if (o.plots) {
    rc = run_script(fmt::format("/usr/bin/python3 {}/tools/plot_results.py '{}'", GREENWAVE_SOURCE_DIR, o.out_dir), err);
    if (rc == 0 && !o.against.empty())
      rc = run_script(fmt::format("/usr/bin/python3 {}/tools/plot_baseline.py '{}' '{}' '{}/fig_baseline_position_time.png'",
                                  GREENWAVE_SOURCE_DIR, o.against, o.out_dir, o.out_dir),
                      err);
  }
  return rc;
}

}  // namespace gw::sim
