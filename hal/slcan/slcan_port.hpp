// A CanPort speaking SLCAN (the Lawicel serial-line protocol, slcan_codec.hpp) over a
// ByteStream: a UART on the target, a tty, pty or UNIX socket on the host
// (posix_byte_stream.hpp). Firmware rules: fixed buffers, no heap, no OS header.
//
// Two roles, the two ends of a serial CAN adapter's line:
//   initiator  the PC side (like slcand or python-can): open() writes C, S<n>, O; close()
//              writes C. Replies that arrive (\r, z, Z, V/N/F values: ok; BEL: error) are
//              counted, never waited for, so a peer that answers nothing works too.
//   device     the adapter side: answers each command line, O \r (BEL if already open),
//              C \r (also when closed: the C that opens every initiator's start-up sequence
//              is not an error, although the CAN232 manual makes C "only active if open"),
//              Sn \r (BEL while open), V Vhhss, N Nxxxx, F Fxx (BEL while closed; flags:
//              receive queue full, overrun since the last F), and BEL to every bad line and
//              every command it does not implement; each frame line it takes is acknowledged
//              z\r / Z\r, as the CAN232 manual's transmit commands reply.
// The channel rule, the same in both roles: frames move only while the channel is open. A
// frame line that arrives while it is closed is dropped and counted (dropped_closed; a device
// answers BEL), and send() while it is closed returns Status::closed (tx_closed). A device's
// channel opens on O and closes on C (or starts open: SlcanConfig::open_at_start); an
// initiator's between open() and close(). Lines meant for the other role (commands reaching
// an initiator, replies reaching a device) are counted in ignored_lines and not answered.
//
// Received frames pass the CanPort filters when they are parsed and wait in a fixed queue of
// kRxQueueFrames (full: the new frame is lost, rx_overruns). receive(frame, timeout_us) returns
// a queued frame at once; otherwise it reads the stream, waiting up to timeout_us for the first
// bytes and then taking only what is already there: when those bytes complete no frame (a reply,
// a command, half a line) it returns Status::timeout early rather than wait again. Commands are
// answered while receive() or send() reads the stream (send() first takes what is waiting, so
// a peer's replies never pile up unread). A stream that fails or whose peer closes gives
// Status::closed from then on (peer_closed, counted once), after the frames already queued.
// Own frames are never echoed back (the line has no loopback); receive_own is not honoured.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/byte_stream.hpp"
#include "hal/can_port.hpp"
#include "hal/slcan/slcan_codec.hpp"

namespace gw::hal {

enum class SlcanRole : std::uint8_t { initiator, device };

struct SlcanConfig {
  SlcanRole role = SlcanRole::initiator;
  // Initiator: the n of the S<n> that open() sends. Device: the code until an S command sets one.
  std::uint8_t bitrate_code = slcan::kDefaultBitrateCode;
  // Device only: the channel is open before any O (for a peer that never sends one).
  bool open_at_start = false;
  // Device only: the V and N replies (two decimal digits each; four letters or digits).
  std::uint8_t hardware_version = 1;
  std::uint8_t software_version = 0;
  char serial_number[4] = {'G', 'W', '0', '1'};
};

// Every counter of a port, by name. The parser's line counts first, then the port's.
struct SlcanStats {
  // Lines received.
  std::uint32_t lines = 0;             // every line, bad ones included
  std::uint32_t frames_received = 0;   // valid frames queued for receive()
  std::uint32_t filtered = 0;          // valid frames the acceptance filters rejected (not an error)
  std::uint32_t dropped_closed = 0;    // valid frames that arrived while the channel was closed
  std::uint32_t rx_overruns = 0;       // valid frames lost: the receive queue was full
  std::uint32_t garbage = 0;           // bad lines, by LineError (slcan_codec.hpp)
  std::uint32_t truncated = 0;
  std::uint32_t overlong = 0;
  std::uint32_t dlc_too_large = 0;
  std::uint32_t id_out_of_range = 0;
  std::uint32_t invalid_commands = 0;
  std::uint32_t commands_ok = 0;       // device: commands carried out and answered
  std::uint32_t commands_refused = 0;  // device: valid commands refused in this state (BEL)
  std::uint32_t ok_replies = 0;        // initiator: \r, z, Z and V/N/F replies received
  std::uint32_t bel_replies = 0;       // initiator: BEL replies received
  std::uint32_t ignored_lines = 0;     // commands at an initiator, replies at a device
  // Frames sent.
  std::uint32_t frames_sent = 0;
  std::uint32_t fd_refused = 0;        // send() of a CAN FD frame (Status::invalid_frame)
  std::uint32_t invalid_frames = 0;    // send() of a frame validate_frame() refuses
  std::uint32_t tx_closed = 0;         // send() while the channel was closed (Status::closed)
  std::uint32_t write_failures = 0;    // stream writes that failed (frames, commands, replies)
  std::uint32_t peer_closed = 0;       // 1 once the stream failed or the peer closed
};

class SlcanPort final : public CanPort, private slcan::LineSink {
 public:
  static constexpr std::size_t kRxQueueFrames = 32;  // frames parsed but not yet received
  static constexpr std::size_t kReadChunk = 64;      // bytes taken from the stream per read

  // The stream must outlive the port. The channel starts closed (device: unless open_at_start).
  // Inline, with the destructor and every virtual: the class has no key function and its vtable
  // is emitted only where a port is made, so host code built with RTTI (UBSan's vptr check)
  // gets its type info although this library is built without.
  SlcanPort(ByteStream& stream, const SlcanConfig& config)
      : stream_(stream),
        config_(config),
        open_(config.role == SlcanRole::device && config.open_at_start),
        bitrate_code_(config.bitrate_code) {}
  // An open initiator writes C on the way out, like close().
  ~SlcanPort() override { finish(); }
  SlcanPort(const SlcanPort&) = delete;
  SlcanPort& operator=(const SlcanPort&) = delete;

  // Initiator: writes "C\rS<n>\rO\r" and opens the channel; Status::closed if the write fails.
  // Device: Status::invalid_argument (the peer opens a device's channel).
  Status open();
  // Initiator: writes "C\r" and closes the channel; Status::closed if the write fails.
  // Device: Status::invalid_argument.
  Status close();

  // The virtuals forward to the .cpp (see the constructor).
  Status send(const CanFrame& frame) override { return send_frame(frame); }
  Status receive(CanFrame& frame, std::uint64_t timeout_us) override { return receive_frame(frame, timeout_us); }
  // dropped = bad lines other than invalid commands + dropped_closed + fd_refused +
  // invalid_frames; tx_errors = tx_closed + write_failures; rx_overruns as in stats().
  CanErrorState error_state() const override { return make_error_state(); }

  SlcanStats stats() const;
  SlcanRole role() const { return config_.role; }
  bool channel_open() const { return open_; }
  // The S<n> code in force: the config's, or (device) the last S command's.
  std::uint8_t bitrate_code() const { return bitrate_code_; }
  // False once the stream failed or the peer closed.
  bool stream_alive() const { return !dead_; }

 private:
  void on_line(const slcan::Line& line) override { handle_line(line); }
  void finish();
  Status send_frame(const CanFrame& frame);
  Status receive_frame(CanFrame& frame, std::uint64_t timeout_us);
  CanErrorState make_error_state() const;
  void handle_line(const slcan::Line& line);
  void on_device_command(const slcan::Line& line);
  void enqueue(const CanFrame& f);
  bool pop(CanFrame& f);
  // One read of what is already waiting, parsed (commands answered, frames queued).
  void drain();
  bool write(const std::uint8_t* buf, std::size_t n);
  void reply(slcan::Reply r);
  void mark_dead();

  ByteStream& stream_;
  SlcanConfig config_;
  slcan::LineParser parser_;
  bool open_ = false;
  bool dead_ = false;
  bool overrun_since_flags_ = false;
  std::uint8_t bitrate_code_;
  SlcanStats counters_;  // the port's own counters; the line counts come from parser_
  CanFrame queue_[kRxQueueFrames];
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint8_t read_buf_[kReadChunk] = {};
};

}  // namespace gw::hal
