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
  auto* iso_tp = app.add_flag("--iso-tp", c.iso_tp_transfer, "include a plan transfer in both directions");
  bool no_secoc = false;
  app.add_flag("--no-secoc", no_secoc, "without the SecOC cryptographic PDUs (docs/secoc.md)");
  app.add_option("--stmin-ms", c.iso_tp_stmin_ms, "ISO-TP STmin")->capture_default_str()->check(finite_number(Bound::non_negative));
  app.add_option("--block-size", c.iso_tp_block_size, "ISO-TP block size")->capture_default_str()->check(gw::cli::decimal_unsigned());
  app.add_option("--bitrate", c.bitrate, "nominal (arbitration) bit/s, default the DBC's Baudrate")->capture_default_str()->check(finite_number(Bound::positive));
  auto* iso_tp_fd = app.add_flag("--iso-tp-fd", c.iso_tp_fd, "the plan transfer over CAN FD (frames of the DBC's DLC), not classic CAN")
                        ->needs(iso_tp);
  auto* data_rate = app.add_option("--data-bitrate", c.data_bitrate, "CAN FD data-phase bit/s, default the DBC's GwDataBitrate")
                        ->capture_default_str()
                        ->check(finite_number(Bound::positive));
  bool no_brs = false;
  auto* no_brs_flag = app.add_flag("--no-brs", no_brs, "CAN FD frames without the bit-rate switch (all at the nominal rate)");
  no_brs_flag->excludes(data_rate);
  // Only CAN FD frames have a data phase: without them these options do not apply.
  data_rate->needs(iso_tp_fd);
  no_brs_flag->needs(iso_tp_fd);
  app.add_option("--limit", limit, "exit 1 when the load reaches this percentage")->capture_default_str()->check(finite_number(Bound::positive));
  try {
    app.parse(argc, argv);
    c.secoc = !no_secoc;
    c.brs = !no_brs;
    if (c.data_bitrate < c.bitrate) {
      std::fprintf(stderr, "greenwave-busload: --data-bitrate %u is below the nominal bit rate %u\n",
                   static_cast<unsigned>(c.data_bitrate), static_cast<unsigned>(c.bitrate));
      return 2;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // bad input: exit 2, as every greenwave command
  }
  const gw::tools::ChannelLoad load = gw::tools::channel_load(c);
  std::fputs(gw::tools::format_channel_load(load).c_str(), stdout);
  return load.load_percent < limit ? 0 : 1;
}
