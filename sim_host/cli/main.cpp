// greenwave — host CLI. Thin: parses arguments and calls the command functions.
#include <iostream>

#include <CLI/CLI.hpp>

#include "sim_host/cli/run_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"greenwave — Eco-CACC platoon firmware and host simulator"};
  app.require_subcommand(1);

  gw::sim::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario end to end and write its results folder");
  run_cmd->add_option("--scenario", run.scenario, "bundled scenario name (paper-I, paper-II) or a .toml path")->required();
  run_cmd->add_option("--out", run.out_dir, "results folder")->required();
  run_cmd->add_option("--controller", run.controller, "baseline");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (*run_cmd) return gw::sim::run_command(run, std::cout, std::cerr);
  return 2;
}
