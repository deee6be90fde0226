// Records frames as a candump log (candump_format.hpp), buffered in memory and written in
// 64 KiB chunks. Nothing recorded is lost on a normal end (close/destructor), on
// flush_all_trace_writers() (call it on the host's error/timeout path), or on SIGINT/SIGTERM
// once install_trace_flush_on_signals() is called: the handler writes every open writer's
// committed bytes with write(2) (async-signal-safe) and then re-raises the signal.
// Only SIGKILL can lose the last partial chunk.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

class CandumpWriter {
 public:
  static constexpr std::size_t kBufferBytes = 64 * 1024;

  // Opens (truncates) path; on failure ok() is false and error() says why.
  CandumpWriter(const std::string& path, std::string iface);
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  // false when the file could not be opened, or a write failed (the disk is full): the log
  // then holds every line up to the last chunk written whole, and nothing after.
  bool ok() const { return fd_ >= 0 && !failed_; }
  const std::string& error() const { return error_; }
  // Appends one line. Invalid frames are not written but counted (rejected()).
  bool record(std::uint64_t timestamp_us, const hal::CanFrame& f);
  bool flush();
  bool close();
  std::uint64_t lines() const { return lines_; }
  std::uint64_t rejected() const { return rejected_; }

  // For the signal handler; do not call otherwise.
  void flush_from_signal();

 private:
  int fd_ = -1;
  std::string iface_;
  std::string path_;
  std::string error_;
  char buffer_[kBufferBytes];
  std::atomic<std::size_t> committed_{0};  // bytes of complete lines in buffer_
  std::uint64_t lines_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t on_disk_ = 0;  // bytes written whole (always a line boundary)
  bool failed_ = false;
};

void flush_all_trace_writers();
void install_trace_flush_on_signals();

}  // namespace gw::sim::trace
