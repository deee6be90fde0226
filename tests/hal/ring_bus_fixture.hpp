// Shared by the ring-bus tests: a fresh channel per test on the backend named by the test
// parameter ("inproc" or "ubus"; ubus segments go to the test's temp dir), and a one-byte
// frame helper.
#pragma once

#include <gtest/gtest.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "hal/factory/can_port_factory.hpp"
#include "hal/ringbus/ubus.hpp"

namespace gw::hal::test {

inline CanFrame one_byte_frame(std::uint32_t id, std::uint8_t byte0) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = byte0;
  return f;
}

class RingBusTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
    static int counter = 0;
    // fmt, not "t" + std::string: GCC 12 at -O3 raises a false -Wrestrict on the latter.
    channel_ = fmt::format("t{}-{}", getpid(), counter++);
  }
  void TearDown() override { ubus_remove(channel_); }
  // A new node on this test's channel.
  std::unique_ptr<CanPort> open() {
    std::string error;
    auto p = open_can_port(GetParam() + ":" + channel_, error);
    EXPECT_NE(p, nullptr) << error;
    return p;
  }
  std::string channel_;
};

}  // namespace gw::hal::test
