#include "hal/slcan/slcan_port.hpp"

namespace gw::hal {

using slcan::Command;
using slcan::Line;
using slcan::LineError;
using slcan::LineKind;
using slcan::Reply;

void SlcanPort::finish() {
  if (config_.role == SlcanRole::initiator && open_) (void)close();
}

Status SlcanPort::open() {
  if (config_.role != SlcanRole::initiator) return Status::invalid_argument;
  if (config_.bitrate_code >= slcan::kBitrateCodes) return Status::invalid_argument;
  if (dead_) return Status::closed;
  std::uint8_t cmd[9];
  std::size_t n = slcan::format_command(Command::close, 0, cmd);
  n += slcan::format_command(Command::bitrate, config_.bitrate_code, cmd + n);
  n += slcan::format_command(Command::open, 0, cmd + n);
  if (!write(cmd, n)) return Status::closed;
  open_ = true;
  return Status::ok;
}

Status SlcanPort::close() {
  if (config_.role != SlcanRole::initiator) return Status::invalid_argument;
  open_ = false;
  if (dead_) return Status::closed;
  std::uint8_t cmd[2];
  const std::size_t n = slcan::format_command(Command::close, 0, cmd);
  return write(cmd, n) ? Status::ok : Status::closed;
}

Status SlcanPort::send_frame(const CanFrame& f) {
  switch (slcan::check_encodable(f)) {
    case slcan::EncodeError::fd_frame: ++counters_.fd_refused; return Status::invalid_frame;
    case slcan::EncodeError::invalid_frame: ++counters_.invalid_frames; return Status::invalid_frame;
    case slcan::EncodeError::none: break;
  }
  if (!dead_) drain();
  if (dead_) return Status::closed;
  if (!open_) {
    ++counters_.tx_closed;
    return Status::closed;
  }
  std::uint8_t line[slcan::kMaxLineBytes];
  const std::size_t n = slcan::format_frame(f, line);
  if (!write(line, n)) return Status::closed;
  ++counters_.frames_sent;
  return Status::ok;
}

Status SlcanPort::receive_frame(CanFrame& f, std::uint64_t timeout_us) {
  if (pop(f)) return Status::ok;
  std::uint64_t wait_us = timeout_us;  // the first read waits, later ones take what is there
  while (!dead_) {
    const long n = stream_.read(read_buf_, sizeof read_buf_, wait_us);
    if (n < 0) {
      mark_dead();
      break;
    }
    if (n == 0) return Status::timeout;
    parser_.feed(read_buf_, static_cast<std::size_t>(n), *this);
    if (pop(f)) return Status::ok;
    wait_us = 0;
  }
  return pop(f) ? Status::ok : Status::closed;
}

void SlcanPort::drain() {
  const long n = stream_.read(read_buf_, sizeof read_buf_, 0);
  if (n < 0) {
    mark_dead();
    return;
  }
  parser_.feed(read_buf_, static_cast<std::size_t>(n), *this);
}

void SlcanPort::handle_line(const Line& line) {
  const bool device = config_.role == SlcanRole::device;
  switch (line.kind) {
    case LineKind::frame:
      if (!open_) {
        ++counters_.dropped_closed;
        if (device) reply(Reply::error);
        return;
      }
      enqueue(line.frame);
      if (device) reply(line.frame.extended ? Reply::sent_extended : Reply::sent_standard);
      return;
    case LineKind::command:
      if (device) on_device_command(line);
      else ++counters_.ignored_lines;
      return;
    case LineKind::reply:
      if (device) {
        if (line.reply != Reply::ok) ++counters_.ignored_lines;  // an empty line is no reply
      } else if (line.reply == Reply::error) {
        ++counters_.bel_replies;
      } else {
        ++counters_.ok_replies;
      }
      return;
    case LineKind::bad:
      if (device) reply(Reply::error);  // counted by the parser
      return;
  }
}

void SlcanPort::on_device_command(const Line& line) {
  std::uint8_t out[8];
  std::size_t n = 0;
  bool ok = true;
  switch (line.command) {
    case Command::open:
      ok = !open_;
      open_ = true;
      break;
    case Command::close: open_ = false; break;
    case Command::bitrate:
      ok = !open_;
      if (ok) bitrate_code_ = line.bitrate_code;
      break;
    case Command::version:
      n = slcan::format_version_reply(config_.hardware_version, config_.software_version, out);
      ok = n > 0;
      break;
    case Command::serial_number:
      n = slcan::format_serial_reply(config_.serial_number, out);
      ok = n > 0;
      break;
    case Command::status_flags:
      ok = open_;
      if (ok) {
        const std::uint8_t flags = static_cast<std::uint8_t>((count_ == kRxQueueFrames ? slcan::kFlagRxFifoFull : 0U) |
                                                             (overrun_since_flags_ ? slcan::kFlagDataOverrun : 0U));
        overrun_since_flags_ = false;
        n = slcan::format_flags_reply(flags, out);
      }
      break;
  }
  if (!ok) {
    ++counters_.commands_refused;
    reply(Reply::error);
    return;
  }
  ++counters_.commands_ok;
  if (n > 0) (void)write(out, n);
  else reply(Reply::ok);
}

void SlcanPort::enqueue(const CanFrame& f) {
  if (!accepts(f)) {
    ++counters_.filtered;
    return;
  }
  if (count_ == kRxQueueFrames) {
    ++counters_.rx_overruns;
    overrun_since_flags_ = true;
    return;
  }
  queue_[(head_ + count_) % kRxQueueFrames] = f;
  ++count_;
  ++counters_.frames_received;
}

bool SlcanPort::pop(CanFrame& f) {
  if (count_ == 0) return false;
  f = queue_[head_];
  head_ = (head_ + 1) % kRxQueueFrames;
  --count_;
  return true;
}

bool SlcanPort::write(const std::uint8_t* buf, std::size_t n) {
  if (dead_) return false;
  if (stream_.write(buf, n)) return true;
  ++counters_.write_failures;
  mark_dead();
  return false;
}

void SlcanPort::reply(Reply r) {
  std::uint8_t out[2];
  const std::size_t n = slcan::format_reply(r, out);
  (void)write(out, n);
}

void SlcanPort::mark_dead() {
  if (dead_) return;
  dead_ = true;
  counters_.peer_closed = 1;
}

SlcanStats SlcanPort::stats() const {
  SlcanStats s = counters_;
  const slcan::LineCounts& c = parser_.counts();
  s.lines = c.lines;
  s.garbage = c.garbage;
  s.truncated = c.truncated;
  s.overlong = c.overlong;
  s.dlc_too_large = c.dlc_too_large;
  s.id_out_of_range = c.id_out_of_range;
  s.invalid_commands = c.invalid_commands;
  return s;
}

CanErrorState SlcanPort::make_error_state() const {
  const SlcanStats s = stats();
  CanErrorState e;
  e.tx_errors = s.tx_closed + s.write_failures;
  e.rx_overruns = s.rx_overruns;
  e.dropped = s.garbage + s.truncated + s.overlong + s.dlc_too_large + s.id_out_of_range + s.dropped_closed +
              s.fd_refused + s.invalid_frames;
  return e;
}

}  // namespace gw::hal
