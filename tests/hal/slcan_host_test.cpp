// slcan: on the host: the URI grammar (hal/factory/bus_uri), the POSIX byte stream on a pty and
// on a UNIX socket (hal/slcan/posix_byte_stream), its refusals, and the factory's port (C, S<n>,
// O at open, frames both ways, C when destroyed).
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hal/factory/bus_uri.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/slcan/posix_byte_stream.hpp"

namespace gw::hal {
namespace {

namespace fs = std::filesystem;

// A pty: the master here, the slave's path for the code under test.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) return;
    slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) ::close(master);
  }
  // Everything readable on the master within timeout_ms of the first byte's silence.
  std::string read_all(int timeout_ms = 200) const {
    std::string s;
    for (;;) {
      pollfd p{master, POLLIN, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return s;
      char buf[256];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) return s;
      s.append(buf, static_cast<std::size_t>(n));
    }
  }
  void write(const std::string& s) const { ASSERT_EQ(::write(master, s.data(), s.size()), static_cast<ssize_t>(s.size())); }
  void close() {
    ::close(master);
    master = -1;
  }
};

fs::path scratch() {
  const auto d = fs::temp_directory_path() / ("gw_slcan_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

int listen_unix(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  ::unlink(path.c_str());
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, 1) != 0) return -1;
  return fd;
}

TEST(SlcanUri, ParsesPathAndOptionsInEitherOrder) {
  BusUri u;
  std::string e;
  ASSERT_TRUE(parse_bus_uri("slcan:/dev/ttyACM0", u, e)) << e;
  EXPECT_EQ(u.scheme, BusScheme::slcan);
  EXPECT_EQ(u.name, "/dev/ttyACM0");
  EXPECT_EQ(u.baud, 0U);
  EXPECT_EQ(u.bitrate, 0U);
  EXPECT_EQ(format_bus_uri(u), "slcan:/dev/ttyACM0");
  ASSERT_TRUE(parse_bus_uri("slcan:/tmp/q.sock?bitrate=125000&baud=921600", u, e)) << e;
  EXPECT_EQ(u.name, "/tmp/q.sock");
  EXPECT_EQ(u.baud, 921600U);
  EXPECT_EQ(u.bitrate, 125000U);
  EXPECT_EQ(format_bus_uri(u), "slcan:/tmp/q.sock?baud=921600&bitrate=125000");
  ASSERT_TRUE(parse_bus_uri("slcan:rel/tty?bitrate=1000000", u, e)) << e;
  EXPECT_EQ(format_bus_uri(u), "slcan:rel/tty?bitrate=1000000");
  BusUri again;
  ASSERT_TRUE(parse_bus_uri(format_bus_uri(u), again, e));
  EXPECT_EQ(again.bitrate, 1000000U);
  EXPECT_EQ(again.baud, 0U);
}

TEST(SlcanUri, RefusesWithAMessageNamingTheUri) {
  struct Case {
    const char* uri;
    const char* message;
  };
  const Case cases[] = {
      {"slcan:", "bus URI 'slcan:': missing device path (e.g. slcan:/dev/ttyACM0)"},
      {"slcan:?baud=9600", "bus URI 'slcan:?baud=9600': missing device path"},
      {"slcan:/dev/my tty", "bus URI 'slcan:/dev/my tty': invalid device path '/dev/my tty' (at most 4096 bytes, no "
                            "whitespace or control characters)"},
      {"slcan:/dev/x?", "bus URI 'slcan:/dev/x?': empty option"},
      {"slcan:/dev/x?baud=9600&", "bus URI 'slcan:/dev/x?baud=9600&': empty option"},
      {"slcan:/dev/x?speed=9600", "bus URI 'slcan:/dev/x?speed=9600': unknown option 'speed' (slcan takes "
                                  "?baud=<line speed> and &bitrate=<CAN bit rate>)"},
      {"slcan:/dev/x?wake=g", "unknown option 'wake'"},
      {"slcan:/dev/x?baud=9600&baud=9600", "bus URI 'slcan:/dev/x?baud=9600&baud=9600': option 'baud' given twice"},
      {"slcan:/dev/x?baud=12345", "bus URI 'slcan:/dev/x?baud=12345': baud '12345' is not a serial line speed (one of "
                                  "50, 75, 110,"},
      {"slcan:/dev/x?baud=", "baud '' is not a serial line speed"},
      {"slcan:/dev/x?baud=0115200", "baud '0115200' is not a serial line speed"},
      {"slcan:/dev/x?bitrate=750000", "bus URI 'slcan:/dev/x?bitrate=750000': bitrate '750000' has no SLCAN S code "
                                      "(one of 10000 (S0), 20000 (S1), 50000 (S2), 100000 (S3), 125000 (S4), 250000 "
                                      "(S5), 500000 (S6), 800000 (S7), 1000000 (S8))"},
      {"slcan:/dev/x?bitrate=500k", "bitrate '500k' has no SLCAN S code"},
      {"slcan:/dev/x?bitrate=99999999999", "bitrate '99999999999' has no SLCAN S code"},
  };
  for (const auto& c : cases) {
    BusUri u;
    std::string e;
    EXPECT_FALSE(parse_bus_uri(c.uri, u, e)) << c.uri;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.uri << ": " << e;
  }
  BusUri u;
  std::string e;
  EXPECT_FALSE(parse_bus_uri("serial:/dev/x", u, e));
  EXPECT_NE(e.find("(expected socketcan, ubus, inproc or slcan)"), std::string::npos) << e;
}

TEST(SlcanUri, EveryAcceptedBaudHasATermiosSpeed) {
  for (std::uint32_t b : kSerialBauds) EXPECT_TRUE(termios_has_baud(b)) << b;
  EXPECT_FALSE(termios_has_baud(12345));
}

TEST(PosixByteStream, PtyBothWaysThenThePeerCloses) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  std::string e;
  auto s = PosixByteStream::open(pty.slave, 0, e);
  ASSERT_TRUE(s) << e;
  EXPECT_EQ(s->kind(), PosixByteStream::Kind::tty);
  std::uint8_t buf[64];
  EXPECT_EQ(s->read(buf, sizeof buf, 0), 0);
  pty.write("t1230\r");
  const long n = s->read(buf, sizeof buf, 2'000'000);
  ASSERT_EQ(n, 6);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), 6), "t1230\r");  // raw: no CR→LF mapping
  const std::string out = "T000000011AA\r";
  ASSERT_TRUE(s->write(reinterpret_cast<const std::uint8_t*>(out.data()), out.size()));
  EXPECT_EQ(pty.read_all(), out);  // raw: no echo, no output processing
  pty.close();
  EXPECT_EQ(s->read(buf, sizeof buf, 2'000'000), -1);
  EXPECT_EQ(s->read(buf, sizeof buf, 0), -1);
  EXPECT_NE(std::string(s->error()).find("the peer closed the connection"), std::string::npos) << s->error();
  EXPECT_FALSE(s->write(buf, 1));
}

TEST(PosixByteStream, UnixSocketBothWaysThenThePeerCloses) {
  const std::string path = (scratch() / "uart.sock").string();
  const int l = listen_unix(path);
  ASSERT_GE(l, 0);
  std::string e;
  auto s = PosixByteStream::open(path, 0, e);
  ASSERT_TRUE(s) << e;
  EXPECT_EQ(s->kind(), PosixByteStream::Kind::unix_socket);
  const int c = accept(l, nullptr, nullptr);
  ASSERT_GE(c, 0);
  ASSERT_EQ(::write(c, "O\r", 2), 2);
  std::uint8_t buf[16];
  ASSERT_EQ(s->read(buf, sizeof buf, 2'000'000), 2);
  ASSERT_TRUE(s->write(reinterpret_cast<const std::uint8_t*>("\r"), 1));
  char r = 0;
  ASSERT_EQ(::read(c, &r, 1), 1);
  EXPECT_EQ(r, '\r');
  ::close(c);
  EXPECT_EQ(s->read(buf, sizeof buf, 2'000'000), -1);
  EXPECT_FALSE(s->write(buf, 1));  // no SIGPIPE: the test process lives on
  ::close(l);
  fs::remove(path);
}

TEST(PosixByteStream, AWriteToAPeerThatReadsNothingFailsAfterTheStall) {
  Pty pty;
  std::string e;
  auto s = PosixByteStream::open(pty.slave, 0, e, 100'000);
  ASSERT_TRUE(s) << e;
  const std::string block(4096, 'x');
  bool ok = true;
  for (int i = 0; i < 1024 && ok; ++i) ok = s->write(reinterpret_cast<const std::uint8_t*>(block.data()), block.size());
  EXPECT_FALSE(ok);
  EXPECT_NE(std::string(s->error()).find("the peer has read nothing for 0.1 s"), std::string::npos) << s->error();
}

TEST(PosixByteStream, RefusesWhatItCannotUse) {
  const fs::path dir = scratch();
  std::string e;
  EXPECT_FALSE(PosixByteStream::open((dir / "nope").string(), 0, e));
  EXPECT_EQ(e, "slcan: " + (dir / "nope").string() + ": No such file or directory");
  std::ofstream((dir / "plain").string()) << "x";
  EXPECT_FALSE(PosixByteStream::open((dir / "plain").string(), 0, e));
  EXPECT_EQ(e, "slcan: " + (dir / "plain").string() + ": a regular file, not a tty, character device or UNIX socket");
  EXPECT_FALSE(PosixByteStream::open(dir.string(), 0, e));
  EXPECT_NE(e.find(": a directory, not a tty"), std::string::npos) << e;
  EXPECT_FALSE(PosixByteStream::open("/dev/null", 9600, e));
  EXPECT_EQ(e, "slcan: /dev/null: ?baud= applies to a tty, and this character device is not one (it has no line speed)");
  auto null = PosixByteStream::open("/dev/null", 0, e);
  ASSERT_TRUE(null) << e;
  EXPECT_EQ(null->kind(), PosixByteStream::Kind::char_device);

  const std::string sock = (dir / "s.sock").string();
  const int l = listen_unix(sock);
  ASSERT_GE(l, 0);
  EXPECT_FALSE(PosixByteStream::open(sock, 115200, e));
  EXPECT_EQ(e, "slcan: " + sock + ": ?baud= applies to a tty, not to a UNIX socket (it has no line speed)");
  ::close(l);  // the socket file stays, nobody listens
  EXPECT_FALSE(PosixByteStream::open(sock, 0, e));
  EXPECT_EQ(e, "slcan: " + sock + ": connect: Connection refused");

  fs::path deep = dir;
  while (deep.string().size() < 120) deep /= "dddddddddddddddddddd";
  fs::create_directories(deep);
  const fs::path old = fs::current_path();
  fs::current_path(deep);
  const int l2 = listen_unix("s");  // bound by a short relative name
  fs::current_path(old);
  ASSERT_GE(l2, 0);
  const std::string long_path = (deep / "s").string();
  EXPECT_FALSE(PosixByteStream::open(long_path, 0, e));
  EXPECT_EQ(e, "slcan: " + long_path +
                   ": a UNIX socket path must be shorter than 108 bytes (sockaddr_un); use a shorter path or a "
                   "symbolic link");
  ::close(l2);
  fs::remove_all(dir);
}

TEST(SlcanFactory, OpensAnInitiatorOnAPtyAndClosesItWhenDestroyed) {
  Pty pty;
  std::string e;
  auto port = open_can_port("slcan:" + pty.slave + "?bitrate=125000&baud=9600", e);
  ASSERT_TRUE(port) << e;
  EXPECT_EQ(pty.read_all(), "C\rS4\rO\r");
  CanFrame f;
  f.id = 0x18DAF110;
  f.extended = true;
  f.len = 3;
  f.data[0] = 0x02;
  f.data[1] = 0x10;
  f.data[2] = 0x03;
  ASSERT_EQ(port->send(f), Status::ok);
  EXPECT_EQ(pty.read_all(), "T18DAF1103021003\r");
  pty.write("\r\r\rt7FF2ABCD\r");
  CanFrame got;
  ASSERT_EQ(port->receive(got, 2'000'000), Status::ok);
  EXPECT_EQ(got.id, 0x7FFU);
  EXPECT_EQ(got.len, 2);
  EXPECT_EQ(got.data[1], 0xCD);
  const CanFilter none_pass{0x100, kCanSffMask};
  ASSERT_EQ(port->set_filters(&none_pass, 1), Status::ok);  // reaches the SLCAN port inside
  pty.write("t2000\r");
  EXPECT_EQ(port->receive(got, 300'000), Status::timeout);
  port.reset();
  EXPECT_EQ(pty.read_all(), "C\r");
}

TEST(SlcanFactory, DefaultsToS6AndNamesThePathOnFailure) {
  Pty pty;
  std::string e;
  auto port = open_can_port("slcan:" + pty.slave, e);
  ASSERT_TRUE(port) << e;
  EXPECT_EQ(pty.read_all(), "C\rS6\rO\r");
  EXPECT_FALSE(open_can_port("slcan:/nonexistent/tty", e));
  EXPECT_EQ(e, "slcan: /nonexistent/tty: No such file or directory");
}

}  // namespace
}  // namespace gw::hal
