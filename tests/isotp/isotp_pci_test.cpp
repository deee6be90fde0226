// PCI and STmin encodings written out from ISO 15765-2:2016 §9.6.
#include <gtest/gtest.h>

#include "firmware/isotp/isotp_pci.hpp"

namespace gw::fw::isotp {
namespace {

TEST(IsoTpPci, StMinTable20) {
  EXPECT_EQ(st_min_to_us(0x00), 0U);
  EXPECT_EQ(st_min_to_us(0x01), 1000U);
  EXPECT_EQ(st_min_to_us(0x7F), 127000U);
  EXPECT_EQ(st_min_to_us(0xF1), 100U);
  EXPECT_EQ(st_min_to_us(0xF5), 500U);
  EXPECT_EQ(st_min_to_us(0xF9), 900U);
  // Reserved 0x80–0xF0 and 0xFA–0xFF: the sender uses 0x7F.
  EXPECT_EQ(st_min_to_us(0x80), 127000U);
  EXPECT_EQ(st_min_to_us(0xF0), 127000U);
  EXPECT_EQ(st_min_to_us(0xFA), 127000U);
  EXPECT_EQ(st_min_to_us(0xFF), 127000U);
  // Encoding rounds up so the receiver's minimum is honoured.
  EXPECT_EQ(st_min_from_us(0), 0x00);
  EXPECT_EQ(st_min_from_us(100), 0xF1);
  EXPECT_EQ(st_min_from_us(150), 0xF2);
  EXPECT_EQ(st_min_from_us(900), 0xF9);
  EXPECT_EQ(st_min_from_us(901), 0x01);
  EXPECT_EQ(st_min_from_us(20000), 0x14);
  EXPECT_EQ(st_min_from_us(500000), 0x7F);
}

TEST(IsoTpPci, FirstFrame12BitAndEscape) {
  std::uint8_t b[8] = {};
  EXPECT_EQ(write_ff_pci(0x123, b), 2);
  EXPECT_EQ(b[0], 0x11);
  EXPECT_EQ(b[1], 0x23);
  EXPECT_EQ(write_ff_pci(4095, b), 2);
  EXPECT_EQ(b[0], 0x1F);
  EXPECT_EQ(b[1], 0xFF);
  // 25000 = 0x000061A8 > 4095: escape, 10 00 then FF_DL big-endian (§9.6.3.1, Table 14).
  EXPECT_EQ(write_ff_pci(25000, b), 6);
  const std::uint8_t want[6] = {0x10, 0x00, 0x00, 0x00, 0x61, 0xA8};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(b[i], want[i]) << i;
  FirstFrameInfo ff = read_ff_pci(b, 8);
  EXPECT_TRUE(ff.valid);
  EXPECT_EQ(ff.ff_dl, 25000U);
  EXPECT_EQ(ff.data_offset, 6);
}

TEST(IsoTpPci, InvalidFirstFramesAreRecognised) {
  const std::uint8_t short_dl[8] = {0x10, 0x07, 0, 0, 0, 0, 0, 0};    // FF_DL 7 fits an SF
  EXPECT_FALSE(read_ff_pci(short_dl, 8).valid);
  const std::uint8_t ok[8] = {0x10, 0x08, 0, 0, 0, 0, 0, 0};
  EXPECT_TRUE(read_ff_pci(ok, 8).valid);
  EXPECT_FALSE(read_ff_pci(ok, 7).valid);                             // CAN_DL must be 8
  const std::uint8_t esc_small[8] = {0x10, 0x00, 0x00, 0x00, 0x0F, 0xFF, 0, 0};  // 4095: no escape
  EXPECT_FALSE(read_ff_pci(esc_small, 8).valid);
  EXPECT_EQ(pci_type(0x21), PciType::consecutive);
  EXPECT_EQ(pci_type(0x30), PciType::flow_control);
  EXPECT_EQ(pci_type(0x40), PciType::invalid);
}

// §9.6.5: FC byte0 = 0x3S (S = FlowStatus: 0 CTS, 1 WAIT, 2 OVFLW), byte1 = BS, byte2 = STmin.
TEST(IsoTpPci, FlowControl) {
  std::uint8_t out[3] = {};
  ASSERT_EQ(write_fc_pci(FlowStatus::continue_to_send, 0, 0, out), 3);
  EXPECT_EQ(out[0], 0x30);
  EXPECT_EQ(out[1], 0x00);
  EXPECT_EQ(out[2], 0x00);
  (void)write_fc_pci(FlowStatus::wait, 8, 0xF5, out);
  EXPECT_EQ(out[0], 0x31);
  EXPECT_EQ(out[1], 0x08);
  EXPECT_EQ(out[2], 0xF5);
  (void)write_fc_pci(FlowStatus::overflow, 0, 0x14, out);
  EXPECT_EQ(out[0], 0x32);
  EXPECT_EQ(out[2], 0x14);
  EXPECT_EQ(pci_type(out[0]), PciType::flow_control);
}

}  // namespace
}  // namespace gw::fw::isotp
