#include "sim_host/trace/candump_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "hal/can_status.hpp"
#include "sim_host/trace/candump_format.hpp"
#include "sim_host/trace/trace_line.hpp"

namespace gw::sim::trace {
namespace {

// Fixed-size registry so the signal handler walks it without locks or allocation.
constexpr std::size_t kMaxWriters = 256;
std::array<std::atomic<CandumpWriter*>, kMaxWriters> g_writers{};

void register_writer(CandumpWriter* w) {
  for (auto& slot : g_writers) {
    CandumpWriter* expected = nullptr;
    if (slot.compare_exchange_strong(expected, w)) return;
  }
}
void unregister_writer(CandumpWriter* w) {
  for (auto& slot : g_writers) {
    CandumpWriter* expected = w;
    if (slot.compare_exchange_strong(expected, nullptr)) return;
  }
}

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

extern "C" void trace_signal_handler(int sig) {
  for (auto& slot : g_writers) {
    if (CandumpWriter* w = slot.load()) w->flush_from_signal();
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

}  // namespace

CandumpWriter::CandumpWriter(const std::string& path, std::string iface) : iface_(std::move(iface)), path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error_ = "candump: cannot open " + path + ": " + std::strerror(errno);
    return;
  }
  register_writer(this);
}

CandumpWriter::~CandumpWriter() { close(); }

bool CandumpWriter::record(std::uint64_t timestamp_us, const hal::CanFrame& f) {
  if (fd_ < 0) return false;
  if (hal::validate_frame(f) != hal::FrameError::none) {
    ++rejected_;
    return false;
  }
  if (committed_.load() + kMaxCandumpLine > kBufferBytes && !flush()) return false;
  const std::size_t at = committed_.load();
  // Formatted in place, no allocation per frame.
  const std::size_t n = format_candump_line_to(buffer_ + at, timestamp_us, iface_, f);
  committed_.store(at + n);  // only now can the signal handler see the line
  ++lines_;
  return true;
}

bool CandumpWriter::flush() {
  if (fd_ < 0 || failed_) return false;
  const std::size_t n = committed_.load();
  const bool ok = write_all(fd_, buffer_, n);
  committed_.store(0);
  if (ok) {
    on_disk_ += n;
    return true;
  }
  // A full disk (ENOSPC, EFBIG, EIO): keep the log a whole number of lines — cut it back to
  // what was on disk before this chunk — and record nothing more. error() says why.
  error_ = "candump: " + path_ + ": write failed: " + std::strerror(errno);
  failed_ = true;
  if (::ftruncate(fd_, static_cast<off_t>(on_disk_)) != 0) error_ += " (and the partial chunk could not be cut off)";
  return false;
}

void CandumpWriter::flush_from_signal() {
  const std::size_t n = committed_.exchange(0);
  if (fd_ >= 0 && !failed_ && !write_all(fd_, buffer_, n)) (void)::ftruncate(fd_, static_cast<off_t>(on_disk_));
}

bool CandumpWriter::close() {
  if (fd_ < 0) return true;
  unregister_writer(this);
  const bool ok = flush();
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  return ok && closed;
}

void flush_all_trace_writers() {
  for (auto& slot : g_writers) {
    if (CandumpWriter* w = slot.load()) w->flush();
  }
}

void install_trace_flush_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = trace_signal_handler;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace gw::sim::trace
