#include "sim_host/cli/run_command.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "sim_host/results/summary_writer.hpp"
#include "sim_host/runner/baseline_run.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace gw::sim {

int run_command(const RunOptions& opt, std::ostream& out, std::ostream& err) {
  Scenario s;
  try {
    s = load_scenario(opt.scenario);
  } catch (const ScenarioError& e) {
    fmt::print(err, "greenwave: scenario error: {}\n", e.what());
    return 2;
  }
  RunResult r;
  if (opt.controller == "baseline") {
    r = run_baseline(s, s.route.t_max_s);
  } else if (opt.controller == "eco-cacc") {
    try {
      r = run_platoon(s);
    } catch (const std::runtime_error& e) {
      fmt::print(err, "greenwave: run failed: {}\n", e.what());
      return 1;
    }
    for (const auto& v : r.vehicles) fmt::print(out, "{}\n", v.decision);
  } else {
    fmt::print(err, "greenwave: unknown controller '{}'\n", opt.controller);
    return 2;
  }
  std::filesystem::create_directories(opt.out_dir);
  write_summary_json(r, opt.out_dir + "/summary.json");
  write_timeseries_csv(r, opt.out_dir + "/timeseries");
  {
    std::ofstream txt(opt.out_dir + "/summary.txt");
    print_summary(r, txt);
  }
  print_summary(r, out);
  fmt::print(out, "results: {}/summary.json, summary.txt, timeseries/\n", opt.out_dir);
  if (opt.plots) {
    // Figures are drawn by matplotlib (Debian's python3-matplotlib, for /usr/bin/python3).
    const std::string cmd = fmt::format("/usr/bin/python3 {}/tools/plot_results.py '{}'", GREENWAVE_SOURCE_DIR, opt.out_dir);
    if (std::system(cmd.c_str()) != 0) {
      fmt::print(err, "greenwave: plotting failed (results are written; run tools/plot_results.py by hand)\n");
      return 1;
    }
  }
  return 0;
}

}  // namespace gw::sim
