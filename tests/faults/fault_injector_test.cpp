// FaultSpec parsing and the FaultInjector's frame faults, each against the real receiver
// (FrameDecoder with its E2E check) where the fault is about detection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "sim_host/faults/fault_injector.hpp"
#include "sim_host/faults/fault_spec.hpp"

namespace gw::sim {
namespace {

FaultSpec spec_of(const std::string& text) {
  std::string err;
  auto s = parse_fault_spec(text, err);
  EXPECT_TRUE(s.has_value()) << err;
  return s.value_or(FaultSpec{});
}

std::string error_of(const std::string& text) {
  std::string err;
  EXPECT_FALSE(parse_fault_spec(text, err).has_value()) << text;
  return err;
}

TEST(FaultSpec, CanonicalTextRoundTrips) {
  const std::string t =
      "can.drop=0.01,can.down.flip=0.002,can.up.crc=0.5,can.delay_ticks=4,can.babble=10:20,can.babble_id=0x5,"
      "can.silence=3:4.5,v2v.loss=0.25,v2v.latency_ms=300,v2v.ge=0.05:0.2:1,v2v.reorder=0.1,v2v.stale=0.02,"
      "spat.loss=0.5,spat.outage=20:60,radar.dropout=0.1,radar.outage=1:2,radar.noise_m=0.3,ecu.restart=3@42.5";
  const FaultSpec a = spec_of(t);
  EXPECT_DOUBLE_EQ(a.down.drop, 0.01);
  EXPECT_DOUBLE_EQ(a.up.drop, 0.01);
  EXPECT_DOUBLE_EQ(a.down.flip, 0.002);
  EXPECT_DOUBLE_EQ(a.up.flip, 0.0);
  EXPECT_EQ(a.babble_id, 0x5U);
  EXPECT_EQ(a.restart_node, 3);
  EXPECT_DOUBLE_EQ(a.restart_t_s, 42.5);
  const std::string canon = to_text(a);
  EXPECT_EQ(to_text(spec_of(canon)), canon);
  EXPECT_EQ(to_text(FaultSpec{}), "");
}

TEST(FaultSpec, SpatChangeAndStallKeysRoundTrip) {
  const FaultSpec a = spec_of(
      "spat.change_t=12.5,spat.change_light=2,spat.change_shift_s=-7.5,spat.change_green_s=30,ecu.stall=4@9,"
      "ecu.stall_ms=250");
  EXPECT_DOUBLE_EQ(a.spat_change.t_s, 12.5);
  EXPECT_EQ(a.spat_change.light, 2);
  EXPECT_DOUBLE_EQ(a.spat_change.shift_s, -7.5);
  EXPECT_DOUBLE_EQ(a.spat_change.green_s, 30.0);
  EXPECT_DOUBLE_EQ(a.spat_change.red_s, 0.0);
  EXPECT_EQ(a.stall_node, 4);
  EXPECT_DOUBLE_EQ(a.stall_t_s, 9.0);
  EXPECT_DOUBLE_EQ(a.stall_ms, 250.0);
  const std::string canon = to_text(a);
  EXPECT_EQ(to_text(spec_of(canon)), canon);
  EXPECT_NE(canon.find("ecu.stall=4@9,ecu.stall_ms=250"), std::string::npos) << canon;
  EXPECT_NE(error_of("ecu.stall_ms=100").find("needs ecu.stall"), std::string::npos);
  EXPECT_NE(error_of("ecu.stall=2@1,ecu.stall_ms=0").find("(0, 60000] ms"), std::string::npos);
  EXPECT_NE(error_of("spat.change_light=1").find("need spat.change_t"), std::string::npos);
  EXPECT_NE(error_of("spat.change_t=3,spat.change_red_s=-1").find("expects a duration"), std::string::npos);
}

// The changed program: green start shifted (kept in [0, cycle)), new durations, other lights
// untouched; a shift of a whole cycle changes nothing.
TEST(LightChange, ShiftsTheGreenStartAndSetsTheDurations) {
  const std::vector<gw::model::SignalTiming> lights{{300.0, 40.0, 30.0, 0.0}, {800.0, 20.0, 20.0, 5.0}};
  gw::sim::LightChange c;
  c.t_s = 10.0;
  c.light = 1;
  c.shift_s = -25.0;
  const auto a = gw::sim::changed_timing(lights[0], c, 0);
  EXPECT_DOUBLE_EQ(a.offset_s, 45.0);
  EXPECT_DOUBLE_EQ(a.green_s, 40.0);
  EXPECT_FALSE(a.is_green(30.0));  // 30 s is 55 s into the new cycle: red
  const auto b = gw::sim::changed_timing(lights[1], c, 1);
  EXPECT_DOUBLE_EQ(b.offset_s, 5.0);
  EXPECT_TRUE(gw::sim::changes_anything(lights, c));
  c.shift_s = 70.0;
  EXPECT_FALSE(gw::sim::changes_anything(lights, c));
  c.green_s = 35.0;
  EXPECT_TRUE(gw::sim::changes_anything(lights, c));
  EXPECT_DOUBLE_EQ(gw::sim::changed_timing(lights[0], c, 0).cycle_s(), 65.0);
  const auto& before = lights[0];
  EXPECT_EQ(&gw::sim::timing_at(before, a, c, 9.99), &before);
  EXPECT_EQ(&gw::sim::timing_at(before, a, c, 10.0), &a);
}

TEST(FaultSpec, ErrorsNameTheKeyAndWhatIsWrong) {
  EXPECT_NE(error_of("can.flop=0.1").find("unknown key 'can.flop'"), std::string::npos);
  EXPECT_NE(error_of("can.drop=1.5").find("can.drop='1.5': expects a probability"), std::string::npos);
  EXPECT_NE(error_of("spat.outage=60:20").find("start < end"), std::string::npos);
  EXPECT_NE(error_of("ecu.restart=0@5").find("<node>@<t_s>"), std::string::npos);
  EXPECT_NE(error_of("can.drop").find("expected key=value"), std::string::npos);
  EXPECT_NE(error_of("v2v.ge=0.1:0:1").find("p_bad_to_good > 0"), std::string::npos);
}

// A VehicleState frame as the host encodes it (E2E counter advancing), and the ECU's decoder.
struct Link {
  gw::fw::FrameEncoder enc;
  gw::fw::FrameDecoder dec{dbc::Node::ecu};
  hal::CanFrame next() {
    dbc::VehicleState m;
    m.speed = 10.0;
    hal::CanFrame f;
    EXPECT_EQ(enc.encode(m, f), dbc::Status::ok);
    return f;
  }
};

TEST(FaultInjector, NothingHappensBeforeReleaseAndLockstepFramesAreNeverTouched) {
  FaultInjector inj(spec_of("can.drop=1"), 2, 1, 10);
  Link l;
  std::vector<hal::CanFrame> out;
  inj.down(0, l.next(), 0, 0.0, out);
  EXPECT_EQ(out.size(), 1U);  // planning phase
  inj.on_release();
  out.clear();
  hal::CanFrame sync;
  sync.id = dbc::SimSync::kId;
  sync.len = 8;
  inj.down(0, sync, 1, 0.01, out);
  EXPECT_EQ(out.size(), 1U);
  inj.down(0, l.next(), 1, 0.01, out);
  EXPECT_EQ(out.size(), 1U);  // the VehicleState was dropped
  EXPECT_EQ(inj.counts().dropped[0], 1U);
}

TEST(FaultInjector, EveryCorruptedProtectedFrameIsRejectedByTheReceiversE2eCheck) {
  FaultInjector inj(spec_of("can.flip=0.1,can.crc=0.1,can.counter=0.1"), 1, 7, 10);
  inj.on_release();
  Link l;
  std::uint64_t accepted_corrupt = 0, delivered = 0;
  for (long t = 0; t < 5000; ++t) {
    const hal::CanFrame f = l.next();
    std::vector<hal::CanFrame> out;
    const auto before = inj.counts().corrupted(0);
    inj.down(0, f, t, t * 0.01, out);
    ASSERT_EQ(out.size(), 1U);
    const bool corrupt = inj.counts().corrupted(0) != before;
    const auto r = l.dec.decode(out[0], static_cast<std::uint32_t>(t * 10));
    ++delivered;
    if (corrupt && r.accepted) ++accepted_corrupt;
    if (corrupt) {
      EXPECT_NE(std::memcmp(out[0].data, f.data, 8), 0);
    }
  }
  const auto& c = inj.counts();
  EXPECT_GT(c.bit_flips[0], 300U);
  EXPECT_GT(c.bad_crc[0], 300U);
  EXPECT_GT(c.bad_counter[0], 300U);
  EXPECT_EQ(accepted_corrupt, 0U);
  const auto rejected = l.dec.drops(gw::fw::DropReason::bad_crc) + l.dec.drops(gw::fw::DropReason::bad_sequence);
  EXPECT_GE(rejected, c.corrupted(0));
  // The counter fault keeps a valid CRC: it is the sequence check that rejects it.
  EXPECT_GE(l.dec.drops(gw::fw::DropReason::bad_sequence), c.bad_counter[0]);
}

TEST(FaultInjector, DuplicateDelayAndHeldFramesComeBackInOrder) {
  FaultInjector inj(spec_of("can.down.delay=1,can.delay_ticks=3"), 1, 1, 10);
  inj.on_release();
  Link l;
  std::vector<hal::CanFrame> out;
  inj.down(0, l.next(), 10, 0.1, out);
  EXPECT_TRUE(out.empty());
  inj.down_due(0, 12, 0.12, out);
  EXPECT_TRUE(out.empty());
  inj.down_due(0, 13, 0.13, out);
  EXPECT_EQ(out.size(), 1U);
  FaultInjector dup(spec_of("can.up.dup=1"), 1, 1, 10);
  dup.on_release();
  out.clear();
  dup.up(0, l.next(), 1, 0.01, out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(std::memcmp(out[0].data, out[1].data, 8), 0);
  gw::fw::FrameDecoder d(dbc::Node::ecu);
  EXPECT_TRUE(d.decode(out[0], 0).accepted);
  EXPECT_FALSE(d.decode(out[1], 0).accepted);  // REPEATED
}

TEST(FaultInjector, SilenceBabbleSpatOutageAndRadarWindows) {
  FaultInjector inj(spec_of("can.silence=1:2,can.babble=3:4,can.babble_per_tick=5,spat.outage=5:6,radar.outage=7:8"),
                    2, 1, 10);
  inj.on_release();
  Link l;
  std::vector<hal::CanFrame> out;
  inj.down(1, l.next(), 150, 1.5, out);
  inj.up(1, l.next(), 150, 1.5, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(inj.counts().silenced, 2U);
  inj.down_due(0, 350, 3.5, out);
  ASSERT_EQ(out.size(), 5U);
  EXPECT_EQ(out[0].id, 0x001U);
  out.clear();
  gw::fw::FrameEncoder enc;
  hal::CanFrame spat;
  ASSERT_EQ(enc.encode_spat_light(0, dbc::SpatLight0{}, spat), dbc::Status::ok);
  inj.down(0, spat, 550, 5.5, out);
  EXPECT_TRUE(out.empty());
  inj.down(0, l.next(), 550, 5.5, out);
  EXPECT_EQ(out.size(), 1U);  // only SPaT is out
  bool valid = true;
  double gap = 12.0;
  inj.radar(1, 7.5, valid, gap);
  EXPECT_FALSE(valid);
  valid = true;
  gap = 12.0;
  inj.radar(1, 8.5, valid, gap);
  EXPECT_TRUE(valid);
  EXPECT_DOUBLE_EQ(gap, 12.0);
}

TEST(FaultInjector, GilbertElliottLossComesInBurstsOfMeanLengthOneOverPBadToGood) {
  FaultInjector inj(spec_of("v2v.ge=0.05:0.25:1"), 2, 3, 10);
  inj.on_release();
  long lost = 0, bursts = 0;
  bool prev = false;
  const long n = 200000;
  for (long i = 0; i < n; ++i) {
    const bool l = inj.v2v_lost(0, i * 0.1);
    lost += l;
    if (l && !prev) ++bursts;
    prev = l;
  }
  // Stationary bad-state share p_gb / (p_gb + p_bg) = 1/6; mean burst 1 / p_bg = 4.
  EXPECT_NEAR(static_cast<double>(lost) / n, 1.0 / 6.0, 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 4.0, 0.2);
}

TEST(FaultInjector, ReorderedBeaconIsOvertakenByTheNextAndStaleOneIsAnOldCopy) {
  FaultInjector inj(spec_of("v2v.reorder=1"), 2, 1, 10);
  inj.on_release();
  hal::CanFrame b;
  b.id = dbc::V2vBeaconRx::kId;
  b.len = 8;
  std::vector<hal::CanFrame> out;
  inj.down(1, b, 100, 1.0, out);
  EXPECT_TRUE(out.empty());
  inj.down_due(1, 110, 1.1, out);
  EXPECT_TRUE(out.empty());  // the next beacon (tick 110) goes first
  inj.down_due(1, 111, 1.11, out);
  EXPECT_EQ(out.size(), 1U);
  FaultInjector st(spec_of("v2v.stale=1,v2v.stale_age=2"), 2, 1, 10);
  st.on_release();
  out.clear();
  for (std::uint8_t i = 0; i < 4; ++i) {
    b.data[7] = i;
    st.down(1, b, 100 + 10 * i, 1.0 + i * 0.1, out);
  }
  ASSERT_EQ(out.size(), 4U);
  EXPECT_EQ(out[3].data[7], 1);  // two beacons older than the one sent
  EXPECT_EQ(st.counts().v2v_stale, 2U);
}

TEST(FaultInjector, SameSeedSameFaultsOtherSeedOtherFaults) {
  auto trace = [](std::uint64_t seed) {
    FaultInjector inj(spec_of("can.drop=0.2,can.flip=0.2,radar.noise_m=0.5"), 1, seed, 10);
    inj.on_release();
    Link l;
    std::vector<std::uint8_t> bytes;
    for (long t = 0; t < 500; ++t) {
      std::vector<hal::CanFrame> out;
      inj.down(0, l.next(), t, t * 0.01, out);
      bytes.push_back(static_cast<std::uint8_t>(out.size()));
      for (const auto& f : out) bytes.insert(bytes.end(), f.data, f.data + 8);
      bool v = true;
      double g = 10.0;
      inj.radar(0, t * 0.01, v, g);
      bytes.push_back(static_cast<std::uint8_t>(std::lround(g * 100.0)));
    }
    return bytes;
  };
  EXPECT_EQ(trace(5), trace(5));
  EXPECT_NE(trace(5), trace(6));
}

TEST(FaultInjector, RestartIsDueOnceAtItsTime) {
  FaultInjector inj(spec_of("ecu.restart=2@3"), 3, 1, 10);
  inj.on_release();
  EXPECT_EQ(inj.restart_due(2.99), 0);
  EXPECT_EQ(inj.restart_due(3.0), 2);
  EXPECT_EQ(inj.restart_due(3.01), 0);
  EXPECT_EQ(inj.counts().restarts, 1U);
}

}  // namespace
}  // namespace gw::sim
