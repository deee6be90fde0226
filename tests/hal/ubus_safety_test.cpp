// ubus channels between users and runs: files are 0600, a file another user owns is refused
// by name, and a channel whose users have all gone (a killed run) is initialised again
// rather than joined with its old nodes and frames.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/ubus.hpp"

namespace gw::hal {
namespace {

class UbusSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
    channel_ = "safety" + std::to_string(getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ubus_remove(channel_);
  }
  void TearDown() override { ubus_remove(channel_); }
  std::string channel_;
};

CanFrame frame(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = 0x5A;
  return f;
}

TEST_F(UbusSafety, FilesAreCreatedPrivate) {
  const mode_t old = ::umask(0);  // even with a permissive umask
  std::string error;
  auto port = open_ubus_port(channel_, error);
  ::umask(old);
  ASSERT_TRUE(port) << error;
  struct stat st {};
  ASSERT_EQ(::stat(ubus_path(channel_).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U);
}

TEST_F(UbusSafety, AnotherUsersChannelIsRefusedByName) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create a file owned by another user";
  { std::ofstream(ubus_path(channel_)) << ""; }
  ASSERT_EQ(::chown(ubus_path(channel_).c_str(), 65534, 65534), 0);
  std::string error;
  EXPECT_FALSE(open_ubus_port(channel_, error));
  EXPECT_NE(error.find("belongs to another user (uid 65534)"), std::string::npos) << error;
}

TEST_F(UbusSafety, StaleChannelOfADeadRunIsInitialisedAgain) {
  std::string error;
  std::uint64_t uids_before = 0;
  {
    auto a = open_ubus_port(channel_, error);
    auto b = open_ubus_port(channel_, error);
    ASSERT_TRUE(a && b) << error;
    ASSERT_EQ(a->send(frame(0x100)), Status::ok);
  }  // every port gone: what a killed run leaves behind (the file stays)
  {
    std::ifstream in(ubus_path(channel_), std::ios::binary);
    ring::RingHeader h;
    in.read(reinterpret_cast<char*>(&h), sizeof h);
    uids_before = h.next_node_uid.load();
  }
  EXPECT_GE(uids_before, 3U);
  auto fresh = open_ubus_port(channel_, error);
  ASSERT_TRUE(fresh) << error;
  std::ifstream in(ubus_path(channel_), std::ios::binary);
  ring::RingHeader h;
  in.read(reinterpret_cast<char*>(&h), sizeof h);
  EXPECT_EQ(h.next_node_uid.load(), 2U) << "a reinitialised ring counts one node (this one)";
  CanFrame f;
  EXPECT_EQ(fresh->receive(f, 0), Status::timeout) << "an old frame was seen";
}

TEST_F(UbusSafety, LiveChannelIsJoinedNotReset) {
  std::string error;
  auto a = open_ubus_port(channel_, error);
  ASSERT_TRUE(a) << error;
  auto b = open_ubus_port(channel_, error);
  ASSERT_TRUE(b) << error;
  ASSERT_EQ(a->send(frame(0x123)), Status::ok);
  CanFrame f;
  ASSERT_EQ(b->receive(f, 100000), Status::ok);
  EXPECT_EQ(f.id, 0x123U);
}

}  // namespace
}  // namespace gw::hal
