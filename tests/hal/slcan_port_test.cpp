// SlcanPort (hal/slcan/slcan_port) against an in-memory ByteStream: the initiator's open and
// close sequences, the device's answers to every command, frames both ways between the two
// roles, the channel rule, filters, FD refusal, bad lines, queue overruns and a closed peer.
#include "hal/slcan/slcan_port.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "tests/hal/memory_byte_stream.hpp"

namespace gw::hal {
namespace {

using test::MemoryByteStream;
using test::MemoryLink;

SlcanConfig initiator(std::uint8_t code = slcan::kDefaultBitrateCode) {
  SlcanConfig c;
  c.role = SlcanRole::initiator;
  c.bitrate_code = code;
  return c;
}

SlcanConfig device(bool open_at_start = false) {
  SlcanConfig c;
  c.role = SlcanRole::device;
  c.open_at_start = open_at_start;
  return c;
}

CanFrame frame(std::uint32_t id, bool ext, bool rtr, std::uint8_t len) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.rtr = rtr;
  f.len = len;
  if (!rtr)
    for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id * 7 + i * 31);
  return f;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.extended == b.extended && a.rtr == b.rtr && !b.fd &&
         std::memcmp(a.data, b.data, sizeof a.data) == 0;
}

// Runs receive() once so the port reads and answers what is waiting.
void service(SlcanPort& p) {
  CanFrame f;
  (void)p.receive(f, 0);
}

TEST(SlcanPort, InitiatorWritesCloseBitrateOpenAtOpenAndCloseAtClose) {
  MemoryLink link;
  {
    SlcanPort p(link.a, initiator(4));
    EXPECT_EQ(link.a.take_written(), "");  // nothing before open()
    EXPECT_FALSE(p.channel_open());
    EXPECT_EQ(p.open(), Status::ok);
    EXPECT_TRUE(p.channel_open());
    EXPECT_EQ(link.a.take_written(), "C\rS4\rO\r");
    EXPECT_EQ(p.close(), Status::ok);
    EXPECT_EQ(link.a.take_written(), "C\r");
    EXPECT_EQ(p.open(), Status::ok);
    (void)link.a.take_written();
  }
  EXPECT_EQ(link.a.take_written(), "C\r");  // the destructor closes an open channel
}

TEST(SlcanPort, InitiatorDefaultBitrateIsS6AndABadCodeIsRefused) {
  MemoryLink link;
  SlcanPort p(link.a, SlcanConfig{});
  EXPECT_EQ(p.open(), Status::ok);
  EXPECT_EQ(link.a.take_written(), "C\rS6\rO\r");
  MemoryLink link2;
  SlcanPort bad(link2.a, initiator(9));
  EXPECT_EQ(bad.open(), Status::invalid_argument);
  EXPECT_EQ(link2.a.take_written(), "");
}

TEST(SlcanPort, InitiatorCountsRepliesAndIgnoresCommands) {
  MemoryLink link;
  SlcanPort p(link.a, initiator());
  ASSERT_EQ(p.open(), Status::ok);
  link.a.inject("\r\a\rz\rZ\rV0101\rNAB12\rF00\rO\rS6\r");
  service(p);
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.ok_replies, 7U);
  EXPECT_EQ(s.bel_replies, 1U);
  EXPECT_EQ(s.ignored_lines, 2U);
  EXPECT_EQ(link.a.take_written(), "C\rS6\rO\r");  // an initiator answers nothing
}

struct Exchange {
  const char* in;
  const char* out;
};

TEST(SlcanPort, DeviceAnswersEveryCommand) {
  MemoryLink link;
  SlcanPort p(link.a, device());
  const Exchange script[] = {
      {"C\r", "\r"},       // closing a closed channel is no error
      {"F\r", "\a"},       // status flags only while open
      {"S4\r", "\r"},      // bit rate while closed
      {"O\r", "\r"},
      {"O\r", "\a"},       // already open
      {"S5\r", "\a"},      // no bit rate change while open
      {"F\r", "F00\r"},
      {"V\r", "V0100\r"},
      {"N\r", "NGW01\r"},
      {"L\r", "\a"},       // not implemented
      {"S9\r", "\a"},      // no such code
      {"Q1\r", "\a"},
      {"#\r", "\a"},       // garbage
      {"\r", ""},          // an empty line: nothing
      {"z\r", ""},         // a reply: not for a device
      {"C\r", "\r"},
      {"S5\r", "\r"},
  };
  for (const auto& e : script) {
    link.a.inject(e.in);
    service(p);
    EXPECT_EQ(link.a.take_written(), e.out) << "after " << e.in;
  }
  EXPECT_EQ(p.bitrate_code(), 5);
  EXPECT_FALSE(p.channel_open());
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.commands_ok, 8U);
  EXPECT_EQ(s.commands_refused, 3U);
  EXPECT_EQ(s.invalid_commands, 3U);
  EXPECT_EQ(s.garbage, 1U);
  EXPECT_EQ(s.ignored_lines, 1U);
  EXPECT_EQ(p.open(), Status::invalid_argument);  // the peer opens a device's channel
  EXPECT_EQ(p.close(), Status::invalid_argument);
}

TEST(SlcanPort, DeviceTakesFramesOnlyWhileOpen) {
  MemoryLink link;
  SlcanPort p(link.a, device());
  CanFrame f;
  link.a.inject("t1230\rT000000011AA\r");
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  EXPECT_EQ(link.a.take_written(), "\a\a");
  EXPECT_EQ(p.stats().dropped_closed, 2U);
  EXPECT_EQ(p.error_state().dropped, 2U);
  EXPECT_EQ(p.send(frame(0x100, false, false, 1)), Status::closed);
  EXPECT_EQ(p.stats().tx_closed, 1U);
  EXPECT_EQ(link.a.take_written(), "");

  link.a.inject("O\rt1230\rT000000011AA\r");
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x123U);
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 1U);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.data[0], 0xAA);
  EXPECT_EQ(link.a.take_written(), "\rz\rZ\r");  // O ok, then each frame acknowledged
  EXPECT_EQ(p.send(frame(0x100, false, false, 1)), Status::ok);
  EXPECT_EQ(link.a.take_written(), "t100100\r");
}

TEST(SlcanPort, DeviceOpenAtStart) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  EXPECT_TRUE(p.channel_open());
  link.a.inject("t7FF0\r");
  CanFrame f;
  EXPECT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x7FFU);
}

TEST(SlcanPort, FramesBothWaysBetweenInitiatorAndDevice) {
  MemoryLink link;
  SlcanPort host(link.a, initiator());
  SlcanPort mcu(link.b, device());
  ASSERT_EQ(host.open(), Status::ok);
  service(mcu);  // answers C, S6, O
  EXPECT_TRUE(mcu.channel_open());
  EXPECT_EQ(mcu.bitrate_code(), 6);
  std::vector<CanFrame> frames;
  for (bool ext : {false, true})
    for (bool rtr : {false, true})
      for (std::uint8_t len = 0; len <= 8; ++len)
        frames.push_back(frame(ext ? 0x1ABCDE00U + len : 0x700U + len, ext, rtr, len));
  for (const auto& f : frames) {
    ASSERT_EQ(host.send(f), Status::ok);
    CanFrame got;
    ASSERT_EQ(mcu.receive(got, 0), Status::ok);
    EXPECT_TRUE(same(f, got)) << f.id;
    ASSERT_EQ(mcu.send(f), Status::ok);
    ASSERT_EQ(host.receive(got, 0), Status::ok);
    EXPECT_TRUE(same(f, got)) << f.id;
  }
  CanFrame none;
  EXPECT_EQ(host.receive(none, 0), Status::timeout);
  const SlcanStats hs = host.stats(), ms = mcu.stats();
  EXPECT_EQ(hs.frames_sent, frames.size());
  EXPECT_EQ(hs.frames_received, frames.size());
  EXPECT_EQ(ms.frames_sent, frames.size());
  EXPECT_EQ(ms.frames_received, frames.size());
  EXPECT_EQ(ms.commands_ok, 3U);
  EXPECT_EQ(hs.ok_replies, 3U + frames.size());  // \r for C, S6, O and a z/Z per frame
  EXPECT_EQ(hs.bel_replies, 0U);
  EXPECT_EQ(host.error_state().dropped + mcu.error_state().dropped, 0U);
}

TEST(SlcanPort, FiltersApplyToReceivedFrames) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  const CanFilter only_200{0x200, kCanSffMask | kCanEffFlag};
  ASSERT_EQ(p.set_filters(&only_200, 1), Status::ok);
  link.a.inject("t1000\rt2000\rT000002000\r");
  CanFrame f;
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x200U);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  EXPECT_EQ(p.stats().filtered, 2U);
  EXPECT_EQ(p.error_state().dropped, 0U);  // filtering is no error
}

TEST(SlcanPort, FdFramesAreRefusedNeverTruncated) {
  MemoryLink link;
  SlcanPort p(link.a, initiator());
  ASSERT_EQ(p.open(), Status::ok);
  (void)link.a.take_written();
  CanFrame fd = frame(0x123, false, false, 8);
  fd.fd = true;
  EXPECT_EQ(p.send(fd), Status::invalid_frame);
  fd.len = 64;
  EXPECT_EQ(p.send(fd), Status::invalid_frame);
  CanFrame bad = frame(0x800, false, false, 0);
  EXPECT_EQ(p.send(bad), Status::invalid_frame);
  EXPECT_EQ(link.a.take_written(), "");
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.fd_refused, 2U);
  EXPECT_EQ(s.invalid_frames, 1U);
  EXPECT_EQ(s.frames_sent, 0U);
  EXPECT_EQ(p.error_state().dropped, 3U);
}

TEST(SlcanPort, BadLinesAreCountedByNameAndDropped) {
  MemoryLink link;
  SlcanPort p(link.a, initiator());
  ASSERT_EQ(p.open(), Status::ok);
  link.a.inject("x\rt12G0\rt1232AA\rt1231AABB\r" + std::string(100, 'T') + "\rt1239\rt8000\rt1230\r");
  CanFrame f;
  ASSERT_EQ(p.receive(f, 0), Status::ok);  // the one good line, after the bad ones
  EXPECT_EQ(f.id, 0x123U);
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.garbage, 2U);
  EXPECT_EQ(s.truncated, 1U);
  EXPECT_EQ(s.overlong, 2U);
  EXPECT_EQ(s.dlc_too_large, 1U);
  EXPECT_EQ(s.id_out_of_range, 1U);
  EXPECT_EQ(s.frames_received, 1U);
  EXPECT_EQ(s.lines, 8U);
  EXPECT_EQ(p.error_state().dropped, 7U);
}

TEST(SlcanPort, InitiatorDropsFramesBeforeOpenAndAfterClose) {
  MemoryLink link;
  SlcanPort p(link.a, initiator());
  CanFrame f;
  link.a.inject("t1230\r");
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  ASSERT_EQ(p.open(), Status::ok);
  link.a.inject("t1240\r");
  EXPECT_EQ(p.receive(f, 0), Status::ok);
  ASSERT_EQ(p.close(), Status::ok);
  link.a.inject("t1250\r");
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  EXPECT_EQ(p.send(f), Status::closed);
  EXPECT_EQ(p.stats().dropped_closed, 2U);
  EXPECT_EQ(p.stats().tx_closed, 1U);
}

TEST(SlcanPort, APartialLineWaitsForItsRest) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  CanFrame f;
  link.a.inject("t12");
  EXPECT_EQ(p.receive(f, 5000), Status::timeout);
  EXPECT_EQ(link.a.last_timeout_us, 0U);  // the first read waited 5000 us, the next only polled
  link.a.inject("32ABCD\r");
  ASSERT_EQ(p.receive(f, 5000), Status::ok);
  EXPECT_EQ(f.len, 2);
  EXPECT_EQ(f.data[1], 0xCD);
  EXPECT_EQ(link.a.last_timeout_us, 5000U);
}

TEST(SlcanPort, SmallReadsStillDeliverEveryFrame) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  link.a.max_read = 1;
  link.a.inject("t1231AA\rt1232BBCC\r");
  CanFrame f;
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.len, 1);
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.len, 2);
}

TEST(SlcanPort, AFullQueueLosesNewFramesCountsThemAndSetsTheFlags) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  std::string many;
  for (int i = 0; i < 40; ++i) many += "t1230\r";  // 6 bytes each
  link.a.inject(many);
  // Each send() first takes one read's worth of what is waiting, answering and queueing it.
  for (int i = 0; i < 4; ++i) ASSERT_EQ(p.send(frame(0x1, false, false, 0)), Status::ok);
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.frames_received, SlcanPort::kRxQueueFrames);
  EXPECT_EQ(s.rx_overruns, 40U - SlcanPort::kRxQueueFrames);
  EXPECT_EQ(p.error_state().rx_overruns, 40U - SlcanPort::kRxQueueFrames);
  (void)link.a.take_written();
  link.a.inject("F\r");
  ASSERT_EQ(p.send(frame(0x1, false, false, 0)), Status::ok);
  EXPECT_EQ(link.a.take_written(), "F09\rt0010\r");  // queue full + data overrun
  CanFrame f;
  for (std::size_t i = 0; i < SlcanPort::kRxQueueFrames; ++i) ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(p.receive(f, 0), Status::timeout);
  link.a.inject("F\r");
  service(p);
  EXPECT_EQ(link.a.take_written(), "F00\r");  // the overrun flag clears once read
}

TEST(SlcanPort, AClosedPeerGivesClosedOnceCountedAfterTheQueuedFrames) {
  MemoryLink link;
  SlcanPort p(link.a, device(true));
  link.a.inject("t1230\rt1240\r");
  link.a.peer_closes();
  CanFrame f;
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  ASSERT_EQ(p.receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x124U);
  EXPECT_EQ(p.receive(f, 0), Status::closed);
  EXPECT_EQ(p.receive(f, 1000), Status::closed);
  EXPECT_EQ(p.send(frame(0x1, false, false, 0)), Status::closed);
  EXPECT_FALSE(p.stream_alive());
  EXPECT_EQ(p.stats().peer_closed, 1U);
}

TEST(SlcanPort, AFailedWriteClosesThePort) {
  MemoryLink link;
  SlcanPort p(link.a, initiator());
  ASSERT_EQ(p.open(), Status::ok);
  link.a.write_fails = true;
  EXPECT_EQ(p.send(frame(0x1, false, false, 0)), Status::closed);
  EXPECT_EQ(p.send(frame(0x1, false, false, 0)), Status::closed);
  const SlcanStats s = p.stats();
  EXPECT_EQ(s.write_failures, 1U);
  EXPECT_EQ(s.peer_closed, 1U);
  EXPECT_EQ(p.error_state().tx_errors, 1U);
  CanFrame f;
  EXPECT_EQ(p.receive(f, 0), Status::closed);
  MemoryLink link2;
  link2.a.write_fails = true;
  SlcanPort q(link2.a, initiator());
  EXPECT_EQ(q.open(), Status::closed);
  EXPECT_FALSE(q.channel_open());
}

}  // namespace
}  // namespace gw::hal
