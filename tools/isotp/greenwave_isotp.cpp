// greenwave-isotp: the firmware's ISO-TP (ISO 15765-2) stack on any greenwave bus URI, with the
// I/O conventions of can-utils isotpsend / isotprecv (payload as space-separated hex on stdin /
// stdout), so the two interoperate on a real vcan with the kernel's can-isotp.
//   greenwave-isotp send --bus socketcan:vcan0 --tx 0x602 --rx 0x603 [--pad] < payload.hex
//   greenwave-isotp recv --bus socketcan:vcan0 --tx 0x603 --rx 0x602 [--block-size N] [--stmin RAW] > payload.hex
// --fd selects ISO 15765-2:2016 over CAN FD (the counterpart of can-utils' -L 72:<tx_dl>:<flags>):
// send uses TX_DL --tx-dl (default 64) with the bit-rate switch unless --no-brs; recv takes
// classic and CAN FD frames alike and sends its flow control as a CAN FD frame, which a
// can-isotp socket in CAN FD mode requires (it only takes frames of its configured MTU).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/isotp/isotp_channel.hpp"
#include "hal/factory/can_port_factory.hpp"

namespace {

std::uint64_t now_us() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

// Pumps frames into the channel and polls it until done() or the deadline.
template <class Done>
bool run(gw::hal::CanPort& port, gw::fw::isotp::Channel& ch, Done done, double timeout_s) {
  const std::uint64_t deadline = now_us() + static_cast<std::uint64_t>(timeout_s * 1e6);
  while (!done()) {
    gw::hal::CanFrame f;
    while (port.receive(f, 0) == gw::hal::Status::ok) ch.on_frame(f, now_us());
    ch.poll(now_us());
    if (done()) break;
    if (now_us() > deadline) return false;
    if (port.receive(f, 200) == gw::hal::Status::ok) ch.on_frame(f, now_us());
  }
  return true;
}

bool read_hex(std::istream& in, std::vector<std::uint8_t>& out) {
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const unsigned long v = std::strtoul(tok.c_str(), &end, 16);
    if (*end != '\0' || v > 0xFF) {
      std::cerr << "greenwave-isotp: '" << tok << "' is not a hex byte\n";
      return false;
    }
    out.push_back(static_cast<std::uint8_t>(v));
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"greenwave-isotp: ISO 15765-2 transfers with greenwave's firmware stack"};
  app.require_subcommand(1);
  std::string uri;
  std::uint32_t tx = 0, rx = 0;
  bool pad = false;
  int block_size = 0, stmin = 0;
  double timeout_s = 10.0;
  bool fd = false, no_brs = false;
  int tx_dl = 0;
  CLI::Option* tx_dl_opt = nullptr;
  for (auto* sub : {app.add_subcommand("send", "send stdin (hex bytes) as one PDU"),
                    app.add_subcommand("recv", "receive one PDU, print it as hex bytes")}) {
    sub->add_option("--bus", uri, "bus URI")->required();
    sub->add_option("--tx", tx, "CAN ID we send on")->required();
    sub->add_option("--rx", rx, "CAN ID we receive on")->required();
    sub->add_flag("--pad", pad, "pad frames to 8 bytes with 0xCC");
    sub->add_option("--block-size", block_size, "BS announced in our flow control (recv)");
    sub->add_option("--stmin", stmin, "STmin (raw encoding) announced in our flow control (recv)");
    sub->add_option("--timeout", timeout_s, "seconds");
    sub->add_flag("--fd", fd, "CAN FD frames (ISO 15765-2:2016)");
    sub->add_flag("--no-brs", no_brs, "CAN FD frames without the bit-rate switch (needs --fd)");
  }
  tx_dl_opt = app.get_subcommand("send")->add_option("--tx-dl", tx_dl,
                                                     "TX_DL: 8, 12, 16, 20, 24, 32, 48, 64 (needs --fd; default 64)");
  CLI11_PARSE(app, argc, argv);
  if (!fd && (no_brs || tx_dl_opt->count() > 0)) {
    std::cerr << "greenwave-isotp: " << (no_brs ? "--no-brs" : "--tx-dl") << " needs --fd\n";
    return 2;
  }
  gw::fw::isotp::Config cfg;
  cfg.tx_id = tx;
  cfg.rx_id = rx;
  cfg.padding = pad;
  cfg.block_size = static_cast<std::uint8_t>(block_size);
  cfg.st_min_raw = static_cast<std::uint8_t>(stmin);
  cfg.fd = fd;
  cfg.brs = !no_brs;
  cfg.tx_dl = static_cast<std::uint8_t>(fd ? (tx_dl_opt->count() > 0 ? tx_dl : 64) : 8);
  const char* bad = tx_dl < 0 || tx_dl > 64 ? "out of range" : gw::fw::isotp::config_error(cfg);
  if (bad != nullptr) {
    std::cerr << "greenwave-isotp: --tx-dl " << tx_dl << ": " << bad << '\n';
    return 2;
  }
  std::string error;
  auto port = gw::hal::open_can_port(uri, error);
  if (!port) {
    std::cerr << "greenwave-isotp: " << error << '\n';
    return 1;
  }
  // Only the frames of our rx ID: one exact-ID filter (ID, standard frames only, no RTR). On
  // SocketCAN that puts our socket in the kernel's single-ID receive list rather than its
  // all-frames list, so a frame from a can-isotp sender that bound after us reaches that
  // sender's echo handler before it reaches us: our FC can then never arrive before the sender
  // waits for it (docs/canfd.md "can-isotp drops an FC that overtakes its echo").
  const gw::hal::CanFilter only_rx{rx, gw::hal::kCanSffMask | gw::hal::kCanEffFlag | gw::hal::kCanRtrFlag};
  if (rx > gw::hal::kCanSffMask || port->set_filters(&only_rx, 1) != gw::hal::Status::ok) {
    std::cerr << "greenwave-isotp: --rx 0x" << std::hex << rx << ": not an 11-bit CAN ID, or the filter was refused\n";
    return 2;
  }
  auto ep = std::make_unique<gw::fw::isotp::Endpoint<gw::fw::isotp::kPlanRxCapacity>>(cfg, *port);
  auto& ch = ep->channel();
  if (app.got_subcommand("send")) {
    std::vector<std::uint8_t> data;
    if (!read_hex(std::cin, data)) return 2;
    if (!ch.sender().start(data.data(), static_cast<std::uint32_t>(data.size()), now_us())) {
      std::cerr << "greenwave-isotp: cannot start a transfer of " << data.size() << " bytes\n";
      return 1;
    }
    if (!run(*port, ch, [&] { return !ch.sender().busy(); }, timeout_s)) {
      std::cerr << "greenwave-isotp: send timed out\n";
      return 1;
    }
    const auto r = ch.sender().result();
    if (r != gw::fw::isotp::Result::ok) {
      std::cerr << "greenwave-isotp: send failed: " << gw::fw::isotp::to_string(r) << '\n';
      return 1;
    }
    return 0;
  }
  // One PDU: done when it is complete or its reception failed (overflow, wrong SN, N_Cr, ...).
  const auto failed = [&] {
    const auto r = ch.receiver().last_result();
    return r != gw::fw::isotp::Result::ok && r != gw::fw::isotp::Result::in_progress;
  };
  if (!run(*port, ch, [&] { return ch.receiver().has_message() || failed(); }, timeout_s)) {
    std::cerr << "greenwave-isotp: nothing received within " << timeout_s << " s\n";
    return 1;
  }
  if (!ch.receiver().has_message()) {
    std::cerr << "greenwave-isotp: reception failed: " << gw::fw::isotp::to_string(ch.receiver().last_result()) << '\n';
    return 1;
  }
  const auto* d = ch.receiver().data();
  for (std::uint32_t i = 0; i < ch.receiver().size(); ++i) std::printf("%02X ", d[i]);
  std::printf("\n");
  return 0;
}
