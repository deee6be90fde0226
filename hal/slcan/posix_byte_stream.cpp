#include "hal/slcan/posix_byte_stream.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace gw::hal {

namespace {

// termios speed constant of a line speed; false when there is none.
bool baud_constant(std::uint32_t baud, speed_t& out) {
  struct Pair {
    std::uint32_t baud;
    speed_t speed;
  };
  static constexpr Pair kSpeeds[] = {
      {50, B50},         {75, B75},         {110, B110},         {134, B134},         {150, B150},
      {200, B200},       {300, B300},       {600, B600},         {1200, B1200},       {1800, B1800},
      {2400, B2400},     {4800, B4800},     {9600, B9600},       {19200, B19200},     {38400, B38400},
      {57600, B57600},   {115200, B115200}, {230400, B230400},   {460800, B460800},   {500000, B500000},
      {576000, B576000}, {921600, B921600}, {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
      {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000},
  };
  for (const Pair& p : kSpeeds) {
    if (p.baud == baud) {
      out = p.speed;
      return true;
    }
  }
  return false;
}

timespec to_timespec(std::uint64_t us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(us / 1'000'000U);
  ts.tv_nsec = static_cast<long>((us % 1'000'000U) * 1000U);
  return ts;
}

const char* kind_name(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (one-way)";
  if (S_ISBLK(mode)) return "a block device";
  return "not a file type slcan can use";
}

}  // namespace

bool termios_has_baud(std::uint32_t baud) {
  speed_t s{};
  return baud_constant(baud, s);
}

std::unique_ptr<PosixByteStream> PosixByteStream::open(const std::string& path, std::uint32_t baud, std::string& error,
                                                       std::uint64_t write_stall_us) {
  const std::string where = "slcan: " + path + ": ";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    error = where + std::strerror(errno);
    return nullptr;
  }
  if (S_ISSOCK(st.st_mode)) {
    if (baud != 0) {
      error = where + "?baud= applies to a tty, not to a UNIX socket (it has no line speed)";
      return nullptr;
    }
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path.size() >= sizeof addr.sun_path) {
      error = where + "a UNIX socket path must be shorter than " + std::to_string(sizeof addr.sun_path) +
              " bytes (sockaddr_un); use a shorter path or a symbolic link";
      return nullptr;
    }
    std::memcpy(addr.sun_path, path.c_str(), path.size());
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
      error = where + "socket: " + std::strerror(errno);
      return nullptr;
    }
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      error = where + "connect: " + std::strerror(errno);
      ::close(fd);
      return nullptr;
    }
    const int flags = ::fcntl(fd, F_GETFL);
    ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
    return std::unique_ptr<PosixByteStream>(new PosixByteStream(fd, Kind::unix_socket, path, write_stall_us));
  }
  if (!S_ISCHR(st.st_mode)) {
    error = where + kind_name(st.st_mode) + ", not a tty, character device or UNIX socket";
    return nullptr;
  }
  speed_t speed{};
  const std::uint32_t line_baud = baud != 0 ? baud : kDefaultBaud;
  if (!baud_constant(line_baud, speed)) {
    error = where + "baud " + std::to_string(line_baud) + " has no termios speed";
    return nullptr;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = where + std::strerror(errno);
    return nullptr;
  }
  if (!::isatty(fd)) {
    if (baud != 0) {
      error = where + "?baud= applies to a tty, and this character device is not one (it has no line speed)";
      ::close(fd);
      return nullptr;
    }
    return std::unique_ptr<PosixByteStream>(new PosixByteStream(fd, Kind::char_device, path, write_stall_us));
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    error = where + "tcgetattr: " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    error = where + "cannot set raw mode at " + std::to_string(line_baud) + " baud: " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  return std::unique_ptr<PosixByteStream>(new PosixByteStream(fd, Kind::tty, path, write_stall_us));
}

PosixByteStream::PosixByteStream(int fd, Kind kind, std::string path, std::uint64_t write_stall_us)
    : fd_(fd), kind_(kind), path_(std::move(path)), write_stall_us_(write_stall_us) {}

PosixByteStream::~PosixByteStream() { ::close(fd_); }

void PosixByteStream::fail(const char* what, int err) {
  if (error_[0] != '\0') return;
  if (err != 0) std::snprintf(error_, sizeof error_, "slcan: %s: %s: %s", path_.c_str(), what, std::strerror(err));
  else std::snprintf(error_, sizeof error_, "slcan: %s: %s", path_.c_str(), what);
}

long PosixByteStream::read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) {
  if (error_[0] != '\0') return -1;
  if (n == 0) return 0;
  pollfd p{fd_, POLLIN, 0};
  const timespec ts = to_timespec(timeout_us);
  const int rc = ::ppoll(&p, 1, &ts, nullptr);
  if (rc < 0) {
    if (errno == EINTR) return 0;  // a signal: the caller's loop decides
    fail("poll", errno);
    return -1;
  }
  if (rc == 0) return 0;
  const ssize_t got = ::read(fd_, buf, n);
  if (got > 0) return static_cast<long>(got);
  if (got == 0) {
    fail("the peer closed the connection", 0);
    return -1;
  }
  if (errno == EAGAIN || errno == EINTR) return 0;
  // A pty whose master closed reads EIO; a socket whose peer went away, ECONNRESET.
  fail(errno == EIO || errno == ECONNRESET ? "the peer closed the connection" : "read", errno);
  return -1;
}

bool PosixByteStream::write(const std::uint8_t* buf, std::size_t n) {
  if (error_[0] != '\0') return false;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = kind_ == Kind::unix_socket ? ::send(fd_, buf + done, n - done, MSG_NOSIGNAL)
                                                 : ::write(fd_, buf + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      const timespec ts = to_timespec(write_stall_us_);
      const int rc = ::ppoll(&p, 1, &ts, nullptr);
      if (rc == 0) {
        char what[96];
        std::snprintf(what, sizeof what, "the peer has read nothing for %.1f s",
                      static_cast<double>(write_stall_us_) / 1e6);
        fail(what, 0);
        return false;
      }
      if (rc < 0 && errno != EINTR) {
        fail("poll", errno);
        return false;
      }
      continue;  // room, a hang-up or an error: the next write says which
    }
    const int err = w < 0 ? errno : EIO;
    fail(err == EPIPE || err == EIO || err == ECONNRESET ? "the peer closed the connection" : "write", err);
    return false;
  }
  return true;
}

}  // namespace gw::hal
