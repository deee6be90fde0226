// greenwave-busload: worst-case load of one vehicle channel from the DBC (docs/spec.md §3.4).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "sim_host/cli/cli_checks.hpp"
#include "tools/busload/busload.hpp"

int main(int argc, char** argv) {
  gw::tools::ChannelConfig c;
  double limit = 50.0;
  CLI::App app{"Worst-case CAN load of one greenwave vehicle channel (canbusload formula)"};
  using gw::cli::Bound;
  using gw::cli::finite_number;
  app.add_option("--control-period-ms", c.control_period_ms, "control task period")
      ->capture_default_str()
      ->check(finite_number(Bound::positive));
  app.add_option("--spat-lights", c.spat_lights, "traffic lights broadcast on the channel")->capture_default_str()->check(gw::cli::decimal_unsigned());
  app.add_option("--spat-hz", c.spat_rate_hz, "SPaT rate per light")->capture_default_str()->check(finite_number(Bound::non_negative));
  app.add_option("--v2v-hz", c.v2v_rate_hz, "V2V beacon rate (tx and relayed rx)")->capture_default_str()->check(finite_number(Bound::non_negative));
  app.add_flag("--iso-tp", c.iso_tp_transfer, "include a plan transfer in both directions");
  bool no_secoc = false;
  app.add_flag("--no-secoc", no_secoc, "without the SecOC cryptographic PDUs (docs/secoc.md)");
  app.add_option("--stmin-ms", c.iso_tp_stmin_ms, "ISO-TP STmin")->capture_default_str()->check(finite_number(Bound::non_negative));
  app.add_option("--block-size", c.iso_tp_block_size, "ISO-TP block size")->capture_default_str()->check(gw::cli::decimal_unsigned());
  app.add_option("--bitrate", c.bitrate, "bit/s")->capture_default_str()->check(finite_number(Bound::positive));
  app.add_option("--limit", limit, "exit 1 when the load reaches this percentage")->capture_default_str()->check(finite_number(Bound::positive));
  try {
    app.parse(argc, argv);
    c.secoc = !no_secoc;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // bad input: exit 2, as every greenwave command
  }
  const gw::tools::ChannelLoad load = gw::tools::channel_load(c);
  std::fputs(gw::tools::format_channel_load(load).c_str(), stdout);
  return load.load_percent < limit ? 0 : 1;
}
