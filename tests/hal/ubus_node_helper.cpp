// One bus node in its own process, for ubus_multiprocess_test: joins <channel>, announces
// itself (id 0x7F0, data = node), waits for the parent's go (0x7FF), sends <count> frames
// (id 0x100 + node, data = 32-bit little-endian sequence), then receives until it has every
// frame of every other node. Exit 0 when the broadcast semantics held, 1 with a message
// on stderr otherwise, 2 on a bus error. With "--die-after-go" it exits right after go;
// a node number >= <nodes> makes it a flooder that sends every 50 us until killed.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include "hal/ringbus/ubus.hpp"

using gw::hal::CanFrame;
using gw::hal::Status;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s <channel> <node> <nodes> <count> [--die-after-go]\n", argv[0]);
    return 2;
  }
  const std::string channel = argv[1];
  const int node = std::atoi(argv[2]);
  const int nodes = std::atoi(argv[3]);
  const std::uint32_t count = static_cast<std::uint32_t>(std::atoi(argv[4]));
  const bool die = argc > 5 && std::strcmp(argv[5], "--die-after-go") == 0;
  std::string error;
  auto port = gw::hal::open_ubus_port(channel, error);
  if (!port) {
    std::fprintf(stderr, "node %d: %s\n", node, error.c_str());
    return 2;
  }
  CanFrame hello;
  hello.id = 0x7F0;
  hello.len = 1;
  hello.data[0] = static_cast<std::uint8_t>(node);
  port->send(hello);
  CanFrame f;
  for (;;) {
    if (port->receive(f, 5'000'000) != Status::ok) {
      std::fprintf(stderr, "node %d: no go\n", node);
      return 2;
    }
    if (f.id == 0x7FF) break;
  }
  if (die) return 0;
  if (node >= nodes) {  // a flooder: sends slowly until it is killed (others ignore its id)
    for (std::uint32_t seq = 0;; ++seq) {
      CanFrame out;
      out.id = 0x100U + static_cast<std::uint32_t>(node);
      out.len = 4;
      std::memcpy(out.data, &seq, 4);
      port->send(out);
      usleep(50);
    }
  }
  std::vector<std::uint32_t> next(static_cast<std::size_t>(nodes), 0);
  std::uint32_t sent = 0;
  std::uint32_t parent_total = 0;  // frames the parent has acknowledged (id 0x7E0)
  // Flow control, as a lockstep run has it implicitly: no node runs more than kWindow
  // frames ahead of any other node or of the parent, so a node that is descheduled for a
  // while is never lapped by the 4096-slot ring (that would be an rx overrun, as on vcan).
  constexpr std::uint32_t kWindow = 300;
  auto may_send = [&] {
    if (sent >= count) return false;
    for (int n = 0; n < nodes; ++n) {
      if (n != node && next[static_cast<std::size_t>(n)] + kWindow <= sent) return false;
    }
    return (sent + 1) * static_cast<std::uint32_t>(nodes) <= parent_total + 2000;
  };
  auto done = [&] {
    for (int n = 0; n < nodes; ++n) {
      if (n != node && next[static_cast<std::size_t>(n)] != count) return false;
    }
    return sent == count;
  };
  while (!done()) {
    const bool sending = may_send();
    if (sending) {  // interleave sending and receiving, as an ECU task would
      CanFrame out;
      out.id = 0x100U + static_cast<std::uint32_t>(node);
      out.len = 4;
      std::memcpy(out.data, &sent, 4);
      if (port->send(out) != Status::ok) return 2;
      ++sent;
    }
    // Drain what is there; block (bounded) only once everything is sent.
    for (;;) {
      const Status st = port->receive(f, sending ? 0 : 5'000'000);
      if (st != Status::ok) {
        if (sending) break;
        std::fprintf(stderr, "node %d: timed out waiting for the other nodes' frames\n", node);
        return 1;
      }
      if (f.id == 0x7E0) {
        std::memcpy(&parent_total, f.data, 4);
        if (!sending) break;
        continue;
      }
      if (f.id == 0x7F0 || f.id == 0x7FF) continue;
      const int from = static_cast<int>(f.id) - 0x100;
      if (from == node) {
        std::fprintf(stderr, "node %d: received its own frame\n", node);
        return 1;
      }
      if (from >= nodes && from < 0x6F0) continue;  // a flooder's frame
      std::uint32_t seq = 0;
      std::memcpy(&seq, f.data, 4);
      if (from < 0 || from >= nodes || seq != next[static_cast<std::size_t>(from)]) {
        std::fprintf(stderr, "node %d: from %d got seq %u, expected %u\n", node, from, seq,
                     from >= 0 && from < nodes ? next[static_cast<std::size_t>(from)] : 0U);
        return 1;
      }
      ++next[static_cast<std::size_t>(from)];
      if (done() || !sending) break;
    }
  }
  if (port->error_state().rx_overruns != 0) {
    std::fprintf(stderr, "node %d: %u overruns\n", node, port->error_state().rx_overruns);
    return 1;
  }
  return 0;
}
