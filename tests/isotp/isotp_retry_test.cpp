// The bounded restart of a failed transmission (firmware/isotp/isotp_retry.hpp): the rule on
// its own, and whole transfers over a link that loses chosen frames, driven as a 1 ms task
// would drive them.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/isotp/isotp_channel.hpp"
#include "firmware/isotp/isotp_retry.hpp"

namespace gw::fw::isotp {
namespace {

TEST(IsoTpRetry, TransientResultsAreRetriedUpToTheLimitOthersAreFinal) {
  const RetryRule rule{2, 50'000};
  TransferRetry r;
  r.begin();
  EXPECT_EQ(r.on_end(Result::ok, 0, rule), TransferRetry::Verdict::done);
  for (Result final_result : {Result::buffer_overflow, Result::invalid_fs, Result::error, Result::wrong_sn}) {
    r.begin();
    EXPECT_EQ(r.on_end(final_result, 0, rule), TransferRetry::Verdict::give_up) << to_string(final_result);
    EXPECT_FALSE(r.pending());
  }
  r.begin();
  EXPECT_EQ(r.on_end(Result::timeout_bs, 1'000, rule), TransferRetry::Verdict::retry);
  EXPECT_FALSE(r.take_due(50'999));  // the back-off runs from the failed attempt's end
  EXPECT_TRUE(r.take_due(51'000));
  EXPECT_FALSE(r.take_due(51'000));  // once
  EXPECT_EQ(r.on_end(Result::timeout_a, 60'000, rule), TransferRetry::Verdict::retry);
  EXPECT_TRUE(r.take_due(110'000));
  EXPECT_EQ(r.retries(), 2U);
  EXPECT_EQ(r.on_end(Result::wft_overrun, 120'000, rule), TransferRetry::Verdict::give_up);
  r.begin();  // a new message starts from zero
  EXPECT_EQ(r.retries(), 0U);
  EXPECT_EQ(r.on_end(Result::timeout_bs, 0, rule), TransferRetry::Verdict::retry);
}

// Two channels joined by a link that drops the frames `drop` selects (index in the order they
// were sent, per direction).
class LossyLink {
 public:
  struct End final : hal::CanPort {
    std::vector<hal::CanFrame>* out = nullptr;
    hal::Status send(const hal::CanFrame& f) override {
      out->push_back(f);
      return hal::Status::ok;
    }
    hal::Status receive(hal::CanFrame&, std::uint64_t) override { return hal::Status::timeout; }
    hal::CanErrorState error_state() const override { return {}; }
  };
  LossyLink() {
    a.out = &a_to_b;
    b.out = &b_to_a;
  }
  End a, b;
  std::vector<hal::CanFrame> a_to_b, b_to_a;
};

struct Transfer {
  LossyLink link;
  Config tx_cfg, rx_cfg;
  std::uint8_t tx_fc_buf[8] = {};
  std::vector<std::uint8_t> rx_buf = std::vector<std::uint8_t>(kPlanRxCapacity);
  std::vector<std::uint8_t> message;
  std::vector<int> drop_a_to_b, drop_b_to_a;  // frame indices lost on the way
  int sent_a_to_b = 0, sent_b_to_a = 0;
  int retries = 0;
  Result given_up = Result::ok;

  Transfer(std::uint8_t block_size, std::uint32_t size) {
    tx_cfg.tx_id = 0x602;
    tx_cfg.rx_id = 0x603;
    rx_cfg.tx_id = 0x603;
    rx_cfg.rx_id = 0x602;
    rx_cfg.block_size = block_size;
    message.resize(size);
    for (std::uint32_t i = 0; i < size; ++i) message[i] = static_cast<std::uint8_t>(i * 13U + (i >> 7));
  }

  static bool lost(const std::vector<int>& drop, int index) {
    for (int d : drop)
      if (d == index) return true;
    return false;
  }

  // Runs until the receiver holds a message or the retry gives up; 1 ms steps, frames
  // delivered in the next step.
  void run(Channel& tx, Channel& rx) {
    const RetryRule rule{3, 100'000};
    TransferRetry retry;
    retry.begin();
    ASSERT_TRUE(tx.sender().start(message.data(), static_cast<std::uint32_t>(message.size()), 0));
    bool tx_busy = true;
    for (std::uint64_t now = 1'000; now < 20'000'000 && !rx.receiver().has_message(); now += 1'000) {
      std::vector<hal::CanFrame> ab, ba;
      ab.swap(link.a_to_b);
      ba.swap(link.b_to_a);
      for (const auto& f : ab)
        if (!lost(drop_a_to_b, sent_a_to_b++)) (void)rx.on_frame(f, now);
      for (const auto& f : ba)
        if (!lost(drop_b_to_a, sent_b_to_a++)) (void)tx.on_frame(f, now);
      rx.poll(now);
      tx.poll(now);
      if (tx_busy && !tx.sender().busy()) {
        tx_busy = false;
        const auto v = retry.on_end(tx.sender().result(), now, rule);
        if (v == TransferRetry::Verdict::give_up) {
          given_up = tx.sender().result();
          return;
        }
      }
      if (retry.take_due(now)) {
        ++retries;
        ASSERT_TRUE(tx.sender().start(message.data(), static_cast<std::uint32_t>(message.size()), now));
        tx_busy = true;
      }
    }
  }
};

void expect_intact(const Transfer& t, const Receiver& r) {
  ASSERT_TRUE(r.has_message()) << "given up: " << to_string(t.given_up);
  ASSERT_EQ(r.size(), t.message.size());
  for (std::size_t i = 0; i < t.message.size(); ++i) ASSERT_EQ(r.data()[i], t.message[i]) << i;
}

// BS 0 (the plan transfer's): the only FC is lost; N_Bs, then the whole message again.
TEST(IsoTpRetry, LostFlowControlIsRestartedAndArrivesIntact) {
  Transfer t(0, 15'030);
  t.drop_b_to_a = {0};
  Channel tx(t.tx_cfg, t.link.a, t.tx_fc_buf, sizeof t.tx_fc_buf);
  Channel rx(t.rx_cfg, t.link.b, t.rx_buf.data(), static_cast<std::uint32_t>(t.rx_buf.size()));
  t.run(tx, rx);
  expect_intact(t, rx.receiver());
  EXPECT_EQ(t.retries, 1);
  EXPECT_EQ(rx.receiver().stats().completed, 1U);
  // The first FF's reception was still waiting for CFs (N_Cr 1 s = N_Bs): either its N_Cr or
  // the new FF ended it, counted once.
  EXPECT_EQ(rx.receiver().stats().timeouts_cr + rx.receiver().stats().unexpected_pdu, 1U);
}

// BS 8: a CF of the second block is lost; the receiver aborts on the wrong SN and sends no
// further FC, the sender's N_Bs expires and it restarts; the new FF replaces the aborted
// reception. (With BS 0 the sender would not hear of it: isotp_retry.hpp.)
TEST(IsoTpRetry, LostConsecutiveFrameWithBlocksIsRestartedAndArrivesIntact) {
  Transfer t(8, 15'030);
  t.drop_a_to_b = {1 + 8 + 3};  // FF, block 1 (8 CFs), the 4th CF of block 2
  Channel tx(t.tx_cfg, t.link.a, t.tx_fc_buf, sizeof t.tx_fc_buf);
  Channel rx(t.rx_cfg, t.link.b, t.rx_buf.data(), static_cast<std::uint32_t>(t.rx_buf.size()));
  t.run(tx, rx);
  expect_intact(t, rx.receiver());
  EXPECT_EQ(t.retries, 1);
  EXPECT_EQ(rx.receiver().stats().wrong_sn, 1U);
  EXPECT_EQ(rx.receiver().stats().completed, 1U);
}

// A half-received message is dropped for a new FF: the restart arrives while the receiver is
// still in the old reception (its FC lost, N_Cr not yet run out), and the result is the new
// message only.
TEST(IsoTpRetry, NewFirstFrameDropsTheHalfReceivedMessage) {
  Transfer t(0, 15'030);
  t.rx_cfg.n_cr_us = 5'000'000;  // longer than N_Bs + back-off: the FF must end it
  t.drop_b_to_a = {0};
  Channel tx(t.tx_cfg, t.link.a, t.tx_fc_buf, sizeof t.tx_fc_buf);
  Channel rx(t.rx_cfg, t.link.b, t.rx_buf.data(), static_cast<std::uint32_t>(t.rx_buf.size()));
  t.run(tx, rx);
  expect_intact(t, rx.receiver());
  EXPECT_EQ(rx.receiver().stats().unexpected_pdu, 1U);
  EXPECT_EQ(rx.receiver().stats().timeouts_cr, 0U);
}

// Every FC lost: 1 + 3 attempts, each ended by N_Bs, then given up.
TEST(IsoTpRetry, GivesUpAfterTheLastRestart) {
  Transfer t(0, 100);
  for (int i = 0; i < 10; ++i) t.drop_b_to_a.push_back(i);
  Channel tx(t.tx_cfg, t.link.a, t.tx_fc_buf, sizeof t.tx_fc_buf);
  Channel rx(t.rx_cfg, t.link.b, t.rx_buf.data(), static_cast<std::uint32_t>(t.rx_buf.size()));
  t.run(tx, rx);
  EXPECT_FALSE(rx.receiver().has_message());
  EXPECT_EQ(t.retries, 3);
  EXPECT_EQ(t.given_up, Result::timeout_bs);
  EXPECT_EQ(t.sent_b_to_a, 4);  // one FC per FF, all lost
}

}  // namespace
}  // namespace gw::fw::isotp
