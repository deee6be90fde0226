// Frame validity and filter semantics shared by every backend.
#include <gtest/gtest.h>

#include "hal/can_port.hpp"

namespace gw::hal {
namespace {

CanFrame make(std::uint32_t id, std::uint8_t len, bool ext = false, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.extended = ext;
  f.fd = fd;
  return f;
}

TEST(HalFrameRules, RejectsEachBadFrameWithItsReason) {
  EXPECT_EQ(validate_frame(make(0x7FF, 8)), FrameError::none);
  EXPECT_EQ(validate_frame(make(0x800, 0)), FrameError::standard_id_too_large);
  EXPECT_EQ(validate_frame(make(0x1FFFFFFF, 0, true)), FrameError::none);
  EXPECT_EQ(validate_frame(make(0x20000000, 0, true)), FrameError::extended_id_too_large);
  EXPECT_EQ(validate_frame(make(0x123, 9)), FrameError::classic_len_too_large);
  EXPECT_EQ(validate_frame(make(0x123, 64, false, true)), FrameError::none);
  EXPECT_EQ(validate_frame(make(0x123, 65, false, true)), FrameError::fd_len_too_large);
  EXPECT_EQ(validate_frame(make(0x123, 13, false, true)), FrameError::fd_len_not_a_dlc);
  CanFrame rtr_fd = make(0x123, 0, false, true);
  rtr_fd.rtr = true;
  EXPECT_EQ(validate_frame(rtr_fd), FrameError::fd_remote_frame);
  CanFrame flags = make(0x123, 8, false, true);
  flags.fd_flags = 0x04;
  EXPECT_EQ(validate_frame(flags), FrameError::unknown_fd_flags);
  EXPECT_STREQ(to_string(FrameError::classic_len_too_large), "classic CAN len > 8");
}

TEST(HalFrameRules, FilterUsesSocketCanIdMaskSemantics) {
  // 0x120/0x7F0 passes 0x120..0x12F, standard only when the EFF flag is in the mask.
  const CanFilter f{0x120, 0x7F0 | kCanEffFlag};
  EXPECT_TRUE(f.matches(make(0x12F, 0)));
  EXPECT_FALSE(f.matches(make(0x130, 0)));
  EXPECT_FALSE(f.matches(make(0x120, 0, true)));  // 0x80000120 & mask != 0x120
  EXPECT_EQ(raw_can_id(make(0x120, 0, true)), 0x80000120U);
}

class NullPort final : public CanPort {
 public:
  Status send(const CanFrame&) override { return Status::ok; }
  Status receive(CanFrame&, std::uint64_t) override { return Status::timeout; }
  CanErrorState error_state() const override { return {}; }
};

TEST(HalFrameRules, DefaultAcceptsAllEmptySetAcceptsNone) {
  NullPort p;
  EXPECT_TRUE(p.accepts(make(0x7FF, 0)));
  EXPECT_EQ(p.set_filters(nullptr, 0), Status::ok);
  EXPECT_FALSE(p.accepts(make(0x7FF, 0)));
  CanFilter many[CanPort::kMaxFilters + 1] = {};
  EXPECT_EQ(p.set_filters(many, CanPort::kMaxFilters + 1), Status::invalid_argument);
  EXPECT_EQ(p.clear_filters(), Status::ok);
  EXPECT_TRUE(p.accepts(make(0x001, 0)));
}

}  // namespace
}  // namespace gw::hal
