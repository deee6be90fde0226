// ubus_ports_opened(): the count of ports that have opened a channel, read from its ring, as
// greenwave run uses it to see its ECUs join; -1 for a channel with no usable ring.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <string>

#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/ubus.hpp"

namespace gw::hal {
namespace {

class UbusPortsOpened : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
    channel_ = "opened" + std::to_string(getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ubus_remove(channel_);
  }
  void TearDown() override { ubus_remove(channel_); }
  std::unique_ptr<CanPort> open_port() {
    std::string error;
    auto port = open_ubus_port(channel_, error);
    EXPECT_TRUE(port) << error;
    return port;
  }
  std::string channel_;
};

TEST_F(UbusPortsOpened, CountsEveryPortOpenedOnAFreshChannel) {
  EXPECT_EQ(ubus_ports_opened(channel_), -1) << "no port yet: the channel has no file";
  auto a = open_port();
  EXPECT_EQ(ubus_ports_opened(channel_), 1);
  auto b = open_port();
  EXPECT_EQ(ubus_ports_opened(channel_), 2);
}

TEST_F(UbusPortsOpened, ClosedPortsStayCountedWhileTheChannelIsInUse) {
  auto a = open_port();
  open_port().reset();
  EXPECT_EQ(ubus_ports_opened(channel_), 2);
  auto c = open_port();
  EXPECT_EQ(ubus_ports_opened(channel_), 3);
}

TEST_F(UbusPortsOpened, InitialisedRingWithoutPortsReadsZero) {
  const std::size_t bytes = ring::ring_bytes(ring::kDefaultCapacity);
  const int fd = ::open(ubus_path(channel_).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(bytes)), 0);
  void* base = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  ASSERT_NE(base, MAP_FAILED);
  ASSERT_TRUE(ring::ring_init(base, ring::kDefaultCapacity, true));
  ::munmap(base, bytes);
  EXPECT_EQ(ubus_ports_opened(channel_), 0);
}

TEST_F(UbusPortsOpened, MissingOrUnusableChannelReadsMinusOne) {
  EXPECT_EQ(ubus_ports_opened(channel_), -1) << "missing";
  EXPECT_EQ(ubus_ports_opened("bad/name"), -1) << "invalid name";
  { std::ofstream(ubus_path(channel_)) << ""; }
  EXPECT_EQ(ubus_ports_opened(channel_), -1) << "empty file (shorter than a ring header)";
  {
    std::ofstream f(ubus_path(channel_), std::ios::binary);
    const std::string zeros(sizeof(ring::RingHeader), '\0');
    f << zeros;
  }
  EXPECT_EQ(ubus_ports_opened(channel_), -1) << "a header never initialised";
}

}  // namespace
}  // namespace gw::hal
