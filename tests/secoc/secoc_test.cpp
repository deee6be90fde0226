// firmware/secoc: mbedTLS CMAC wiring against RFC 4493, freshness reconstruction and the
// sender's restart rule, and the receiver's verdicts — verified, forged, replayed, forged
// sender, flood (alarm and healing), unpaired and no time reference.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/secoc/receiver.hpp"
#include "firmware/secoc/signer.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/scenario/secoc_keys.hpp"

namespace {

using namespace gw::fw::secoc;
namespace dbc = gw::dbc;

Key key_of(std::uint8_t first) {
  Key k;
  for (std::size_t i = 0; i < 16; ++i) k.bytes[i] = static_cast<std::uint8_t>(first + i);
  return k;
}

// RFC 4493 §4 test key and messages.
TEST(SecOcCmac, Rfc4493Vectors) {
  const std::uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
  Key k;
  std::memcpy(k.bytes, key, 16);
  Cmac c;
  ASSERT_TRUE(c.set_key(k));
  std::uint8_t out[16];
  ASSERT_TRUE(c.mac(nullptr, 0, out));
  const std::uint8_t empty[16] = {0xbb, 0x1d, 0x69, 0x29, 0xe9, 0x59, 0x37, 0x28,
                                  0x7f, 0xa3, 0x7d, 0x12, 0x9b, 0x75, 0x67, 0x46};
  EXPECT_EQ(0, std::memcmp(out, empty, 16));
  const std::uint8_t m16[16] = {0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96,
                                0xe9, 0x3d, 0x7e, 0x11, 0x73, 0x93, 0x17, 0x2a};
  const std::uint8_t t16[16] = {0x07, 0x0a, 0x16, 0xb4, 0x6b, 0x4d, 0x41, 0x44,
                                0xf7, 0x9b, 0xdd, 0x9d, 0xd0, 0x4a, 0x28, 0x7c};
  ASSERT_TRUE(c.mac(m16, 16, out));  // the same context again: reset works
  EXPECT_EQ(0, std::memcmp(out, t16, 16));
  Cmac unkeyed;
  EXPECT_FALSE(unkeyed.mac(m16, 16, out));
}

TEST(SecOcFreshness, ReconstructsAroundTheAnchorAcrossTheTruncationWrap) {
  EXPECT_EQ(reconstruct_freshness(kRunAnchorBase + 500U, kRunAnchorBase + 510U), kRunAnchorBase + 500U);
  EXPECT_EQ(reconstruct_freshness(5U, 3U), 5U);
  const std::uint32_t span = kFreshnessTxMask + 1U;
  // Sender just past a wrap of the 24 bits, receiver just before it, and the reverse.
  EXPECT_EQ(reconstruct_freshness(2U, span - 3U), span + 2U);
  EXPECT_EQ(reconstruct_freshness(span - 3U, span + 2U), span - 3U);
}

TEST(SecOcFreshness, CounterIsMonotonicAndARestartedSenderResumesAboveEverythingItSent) {
  FreshnessCounter c;
  EXPECT_EQ(c.next(anchor(false, 0)), 0U);
  EXPECT_EQ(c.next(anchor(false, 0)), 1U);  // two PDUs in one Hold tick: still increasing
  EXPECT_EQ(c.next(anchor(true, 0)), kRunAnchorBase);
  EXPECT_EQ(c.next(anchor(true, 10)), kRunAnchorBase + 10U);
  const std::uint32_t before = c.next(anchor(true, 20));
  FreshnessCounter restarted;  // RAM lost; first PDU at Run tick 21
  EXPECT_GT(restarted.next(anchor(true, 21)), before);
}

class SecOcRx : public ::testing::Test {
 protected:
  void SetUp() override {
    prov.enabled = true;
    prov.spat = key_of(0x10);
    prov.own = key_of(0x30);
    prov.predecessor = key_of(0x20);
    prov.has_predecessor = true;
    rx.init(prov);
    ASSERT_TRUE(lights.init(prov.spat));
    ASSERT_TRUE(pred.init(prov.predecessor));
    ASSERT_TRUE(other_vehicle.init(key_of(0x40)));
  }
  gw::hal::CanFrame spat_pdu(std::uint8_t counter, bool green) {
    dbc::SpatLight0 m;
    m.phase = green ? dbc::Phase::green : dbc::Phase::red;
    m.time_to_change = 12.3;
    m.stop_line_position = 300;
    m.green_duration = 40.0;
    m.red_duration = 30.0;
    gw::hal::CanFrame f;
    f.id = dbc::SpatLight1::kId;
    f.len = 8;
    EXPECT_EQ(dbc::pack(m, f.data), dbc::Status::ok);
    EXPECT_TRUE(gw::fw::e2e_protect(dbc::SpatLight1::kE2eDataId, counter, f.data, f.len));
    return f;
  }
  gw::hal::CanFrame sign_spat(const gw::hal::CanFrame& pdu, std::uint32_t at) {
    gw::hal::CanFrame a;
    EXPECT_TRUE(lights.sign<dbc::SpatAuth0>(pdu, dbc::SpatLight1::kE2eDataId, spat_fv, at, dbc::SpatAuth1::kId, a));
    return a;
  }
  gw::hal::CanFrame beacon_pdu(std::uint8_t counter) {
    dbc::V2vBeaconRx m;
    m.input = 0.5;
    m.speed = 10.0;
    gw::hal::CanFrame f;
    f.id = dbc::V2vBeaconRx::kId;
    f.len = 8;
    EXPECT_EQ(dbc::pack(m, f.data), dbc::Status::ok);
    EXPECT_TRUE(gw::fw::e2e_protect(dbc::V2vBeaconRx::kE2eDataId, counter, f.data, f.len));
    return f;
  }
  RxVerdict feed(const gw::hal::CanFrame& f, std::uint32_t at) { return rx.on_frame(f, true, at, out); }

  Provision prov;
  Receiver rx;
  Signer lights, pred, other_vehicle;
  FreshnessCounter spat_fv, beacon_fv;
  gw::hal::CanFrame out;
};

TEST_F(SecOcRx, GenuineSpatIsHeldThenReleasedBitForBit) {
  const auto pdu = spat_pdu(3, false);
  const std::uint32_t t = anchor(true, 100);
  EXPECT_EQ(feed(pdu, t), RxVerdict::held);
  EXPECT_EQ(feed(sign_spat(pdu, t), t), RxVerdict::verified);
  EXPECT_EQ(out.id, pdu.id);
  EXPECT_EQ(0, std::memcmp(out.data, pdu.data, 8));
  EXPECT_EQ(rx.counters().verified_spat, 1U);
  // Frames SecOC does not protect pass untouched.
  gw::hal::CanFrame sync;
  sync.id = dbc::SimSync::kId;
  sync.len = 8;
  EXPECT_EQ(feed(sync, t), RxVerdict::pass);
}

TEST_F(SecOcRx, ForgedGreenIsRejectedAsMacFailure) {
  const std::uint32_t t = anchor(true, 100);
  const auto genuine = spat_pdu(3, false);
  const auto auth = sign_spat(genuine, t);
  const auto forged = spat_pdu(3, true);  // E2E-valid, same counter, says green
  EXPECT_EQ(feed(forged, t), RxVerdict::held);
  EXPECT_EQ(feed(auth, t), RxVerdict::rejected);  // the genuine MAC does not fit the forged bytes
  EXPECT_EQ(rx.counters().mac_fail_spat, 1U);
  EXPECT_EQ(rx.counters().verified_spat, 0U);
}

TEST_F(SecOcRx, AForgedPduSqueezedBeforeTheGenuineMacDoesNotPushTheGenuineOneOut) {
  const std::uint32_t t = anchor(true, 100);
  const auto genuine = spat_pdu(3, false);
  const auto auth = sign_spat(genuine, t);
  EXPECT_EQ(feed(genuine, t), RxVerdict::held);
  EXPECT_EQ(feed(spat_pdu(4, true), t), RxVerdict::held);  // forged green, next counter
  EXPECT_EQ(feed(auth, t), RxVerdict::verified);
  EXPECT_EQ(0, std::memcmp(out.data, genuine.data, 8));
}

TEST_F(SecOcRx, ReplayOfAnAcceptedSpatAndOfAnOldOneAfterRestartIsCountedAsReplay) {
  const auto p1 = spat_pdu(1, false);
  const auto a1 = sign_spat(p1, anchor(true, 100));
  const auto p2 = spat_pdu(2, true);
  const auto a2 = sign_spat(p2, anchor(true, 110));
  EXPECT_EQ(feed(p1, anchor(true, 100)), RxVerdict::held);
  EXPECT_EQ(feed(a1, anchor(true, 100)), RxVerdict::verified);
  EXPECT_EQ(feed(p2, anchor(true, 110)), RxVerdict::held);
  EXPECT_EQ(feed(a2, anchor(true, 110)), RxVerdict::verified);
  // The earlier cycle again, later.
  EXPECT_EQ(feed(p1, anchor(true, 120)), RxVerdict::held);
  EXPECT_EQ(feed(a1, anchor(true, 120)), RxVerdict::rejected);
  EXPECT_EQ(rx.counters().replay_spat, 1U);
  // A receiver that lost its state (restart) still refuses a PDU older than the window.
  Receiver fresh;
  fresh.init(prov);
  const std::uint32_t late = anchor(true, 110 + kFreshnessWindowTicks + 1);
  EXPECT_EQ(fresh.on_frame(p2, true, late, out), RxVerdict::held);
  EXPECT_EQ(fresh.on_frame(a2, true, late, out), RxVerdict::rejected);
  EXPECT_EQ(fresh.counters().replay_spat, 1U);
  // ... but takes the sender's current PDU at once: no resynchronisation message needed.
  const auto p3 = spat_pdu(3, false);
  EXPECT_EQ(fresh.on_frame(p3, true, late, out), RxVerdict::held);
  EXPECT_EQ(fresh.on_frame(sign_spat(p3, late), true, late, out), RxVerdict::verified);
}

TEST_F(SecOcRx, BeaconSignedWithAnotherVehiclesKeyIsAForgedSender) {
  const std::uint32_t t = anchor(true, 200);
  const auto b = beacon_pdu(4);
  gw::hal::CanFrame a;
  FreshnessCounter fv;
  ASSERT_TRUE(other_vehicle.sign<dbc::V2vAuthRx>(b, dbc::V2vBeaconRx::kE2eDataId, fv, t, dbc::V2vAuthRx::kId, a));
  EXPECT_EQ(feed(b, t), RxVerdict::held);
  EXPECT_EQ(feed(a, t), RxVerdict::rejected);
  EXPECT_EQ(rx.counters().mac_fail_beacon, 1U);
  // The predecessor's own signature verifies.
  ASSERT_TRUE(pred.sign<dbc::V2vAuthRx>(b, dbc::V2vBeaconRx::kE2eDataId, beacon_fv, t, dbc::V2vAuthRx::kId, a));
  EXPECT_EQ(feed(b, t), RxVerdict::held);
  EXPECT_EQ(feed(a, t), RxVerdict::verified);
  EXPECT_EQ(rx.counters().verified_beacon, 1U);
}

TEST_F(SecOcRx, FloodOfBadMacsRaisesTheAlarmWhichHealsOnVerifiedPdus) {
  std::uint32_t t = anchor(true, 300);
  for (int i = 0; i < 3; ++i) {
    const auto b = beacon_pdu(static_cast<std::uint8_t>(i));
    gw::hal::CanFrame a;
    FreshnessCounter fv;
    ASSERT_TRUE(other_vehicle.sign<dbc::V2vAuthRx>(b, dbc::V2vBeaconRx::kE2eDataId, fv, t, dbc::V2vAuthRx::kId, a));
    EXPECT_EQ(feed(b, t), RxVerdict::held);
    EXPECT_EQ(feed(a, t), RxVerdict::rejected);
    EXPECT_EQ(rx.beacon_alarm(), i == 2) << i;
  }
  EXPECT_EQ(rx.counters().beacon_alarms, 1U);
  EXPECT_FALSE(rx.spat_alarm());  // the other input is not under attack
  int verified = 0;
  while (rx.beacon_alarm()) {
    const auto b = beacon_pdu(static_cast<std::uint8_t>(verified % 15));
    gw::hal::CanFrame a;
    t += 10;
    ASSERT_TRUE(pred.sign<dbc::V2vAuthRx>(b, dbc::V2vBeaconRx::kE2eDataId, beacon_fv, t, dbc::V2vAuthRx::kId, a));
    (void)feed(b, t);
    ASSERT_EQ(feed(a, t), RxVerdict::verified);
    ASSERT_LT(++verified, 100);
  }
  EXPECT_EQ(verified, kDebounceAlarmLevel);  // healed once the debounce counter is back at 0
}

TEST_F(SecOcRx, UnpairedNoReferenceAndMalformedAreCountedNotUsed) {
  const std::uint32_t t = anchor(true, 400);
  const auto p = spat_pdu(5, false);
  const auto a = sign_spat(p, t);
  EXPECT_EQ(feed(a, t), RxVerdict::rejected);  // MAC without its PDU
  EXPECT_EQ(rx.counters().unpaired, 1U);
  EXPECT_EQ(feed(p, t), RxVerdict::held);
  EXPECT_EQ(feed(spat_pdu(6, true), t), RxVerdict::held);  // another link: held beside it
  EXPECT_EQ(rx.counters().unpaired, 1U);
  EXPECT_EQ(feed(a, t), RxVerdict::verified);  // link 5 finds its own PDU
  EXPECT_EQ(out.data[1] & 0x0F, 5);
  // kHeldPerPdu PDUs of other links push the oldest waiting one (link 6) out: counted.
  for (std::uint8_t c = 7; c < 7 + kHeldPerPdu; ++c) EXPECT_EQ(feed(spat_pdu(c, false), t), RxVerdict::held);
  EXPECT_EQ(rx.counters().unpaired, 2U);
  Receiver boot;
  boot.init(prov);
  EXPECT_EQ(boot.on_frame(p, false, 0, out), RxVerdict::held);
  EXPECT_EQ(boot.on_frame(a, false, 0, out), RxVerdict::rejected);
  EXPECT_EQ(boot.counters().no_reference, 1U);
  gw::hal::CanFrame shortauth = a;
  shortauth.len = 7;
  EXPECT_EQ(feed(shortauth, t), RxVerdict::rejected);
  EXPECT_EQ(rx.counters().malformed, 1U);
}

TEST_F(SecOcRx, DisabledProvisionPassesEverything) {
  Receiver off;
  off.init(Provision{});
  EXPECT_EQ(off.on_frame(spat_pdu(1, true), true, 0, out), RxVerdict::pass);
}

TEST(SecOcKeys, ParsesAndNamesFileAndLineOfEveryError) {
  const auto k = gw::sim::parse_secoc_keys("# c\nspat 000102030405060708090a0b0c0d0e0f\necu01 " + std::string(32, 'a') + "\n", "k");
  ASSERT_EQ(k.keys.size(), 2U);
  EXPECT_EQ(k.keys.at("spat").bytes[15], 0x0f);
  auto err = [](const std::string& text) {
    try {
      (void)gw::sim::parse_secoc_keys(text, "f.keys");
    } catch (const gw::sim::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("spat 00\n"), "f.keys:1: key 'spat': 2 hex digits, expected 32 (AES-128)");
  EXPECT_EQ(err("\nbob " + std::string(32, '0')), "f.keys:2: unknown key name 'bob' (expected spat or ecu01..ecu99)");
  EXPECT_EQ(err("spat " + std::string(31, '0') + "g"), "f.keys:1: key 'spat': 'g' is not a hex digit");
  EXPECT_EQ(err("spat " + std::string(32, '0') + "\nspat " + std::string(32, '1')), "f.keys:2: key 'spat' is given twice");
  EXPECT_EQ(err("ecu01\n"), "f.keys:1: key 'ecu01' has no value (expected 32 hex digits)");
}

TEST(SecOcKeys, ScenarioProvisionsEachImageWithItsOwnPredecessorsAndTheLightsKeyOnly) {
  const auto s = gw::sim::load_scenario(std::string(GW_SECOC_SCENARIO));
  ASSERT_TRUE(s.secoc);
  const auto p1 = gw::sim::secoc_provision(s.secoc_keys, s.secoc, 0);
  const auto p3 = gw::sim::secoc_provision(s.secoc_keys, s.secoc, 2);
  EXPECT_TRUE(p1.enabled);
  EXPECT_FALSE(p1.has_predecessor);
  EXPECT_TRUE(p3.has_predecessor);
  EXPECT_EQ(0, std::memcmp(p3.predecessor.bytes, s.secoc_keys.keys.at("ecu02").bytes, 16));
  EXPECT_EQ(0, std::memcmp(p3.own.bytes, s.secoc_keys.keys.at("ecu03").bytes, 16));
  EXPECT_FALSE(gw::sim::secoc_provision(s.secoc_keys, false, 2).enabled);
}

}  // namespace
