// Host frame builders: signal values through the generated unpackers, clamping, SimSync bytes.
#include <gtest/gtest.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/host_sim/host_frames.hpp"
#include "sim_host/host_sim/progress_line.hpp"

namespace gw::sim {
namespace {

TEST(HostFrames, SimSyncBytes) {
  // Tick 0x01020304 little-endian in bytes 0..3, PeriodMs 10 in byte 4, Command in bits 40..41.
  const auto f = sim_sync_frame(0x01020304U, 0.01, dbc::SimSyncCommand::hold);
  ASSERT_EQ(f.id, 0x010U);
  ASSERT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x04);
  EXPECT_EQ(f.data[3], 0x01);
  EXPECT_EQ(f.data[4], 10);
  EXPECT_EQ(f.data[5], 3);  // Hold = 3 (docs/bus_protocol.md)
  EXPECT_EQ(sim_sync_frame(7, 0.01, dbc::SimSyncCommand::run).data[5], 0);
  EXPECT_EQ(sim_sync_frame(7, 0.01, dbc::SimSyncCommand::stop).data[5], 1);
}

TEST(HostFrames, VehicleStateAndRadarClampToTheDbcRanges) {
  gw::fw::FrameEncoder enc;
  const auto vs = vehicle_state_frame(enc, PlantState{-250.0, 12.345, -11.0});
  dbc::VehicleState m;
  ASSERT_EQ(dbc::unpack(vs.data, vs.len, m), dbc::Status::ok);
  EXPECT_DOUBLE_EQ(m.position, -200.0);  // clamped to the DBC minimum
  EXPECT_NEAR(m.speed, 12.35, 1e-9);     // 0.01 m/s resolution, rounded
  EXPECT_DOUBLE_EQ(m.accel, -10.0);
  const auto rd = radar_frame(enc, true, 300.0, -1.234);
  dbc::Radar r;
  ASSERT_EQ(dbc::unpack(rd.data, rd.len, r), dbc::Status::ok);
  EXPECT_EQ(r.valid, dbc::Valid::valid);
  EXPECT_DOUBLE_EQ(r.gap, 250.0);
  EXPECT_NEAR(r.rel_speed, -1.23, 1e-9);
  const auto none = radar_frame(enc, false, 5.0, 1.0);
  ASSERT_EQ(dbc::unpack(none.data, none.len, r), dbc::Status::ok);
  EXPECT_EQ(r.valid, dbc::Valid::no_target);
}

TEST(HostFrames, SpatPhaseAndTimeToChange) {
  gw::fw::FrameEncoder enc;
  gw::model::SignalTiming light{600.0, 72.0, 88.0, 0.0};
  // t = 70 s: green, 2 s to red. t = 100 s: red, 160 − 100 = 60 s to green.
  dbc::SpatLight0 m;
  auto f = spat_frame(enc, 1, light, 70.0);
  EXPECT_EQ(f.id, 0x401U);
  ASSERT_EQ(dbc::unpack(f.data, f.len, m), dbc::Status::ok);  // the lights share SpatLight0's layout
  EXPECT_EQ(m.phase, dbc::Phase::green);
  EXPECT_NEAR(m.time_to_change, 2.0, 1e-9);
  EXPECT_EQ(m.stop_line_position, 600);
  EXPECT_NEAR(m.green_duration, 72.0, 1e-9);
  EXPECT_NEAR(m.red_duration, 88.0, 1e-9);
  f = spat_frame(enc, 0, light, 100.0);
  EXPECT_EQ(f.id, 0x400U);
  ASSERT_EQ(dbc::unpack(f.data, f.len, m), dbc::Status::ok);
  EXPECT_EQ(m.phase, dbc::Phase::red);
  EXPECT_NEAR(m.time_to_change, 60.0, 1e-9);
}

TEST(ProgressLine, FormatsTimeFactorAndLights) {
  Progress p;
  p.sim_s = 123.45;
  p.wall_s = 3.0;
  p.vehicles = 20;
  p.past_light = {20, 7};
  EXPECT_EQ(format_progress(p, {600.0, 2000.0}),
            "t = 123.5 s  x41.1 real time  light 1 @600 m: 20/20  light 2 @2000 m: 7/20");
  std::FILE* f = std::tmpfile();
  ProgressLine off(f, false, {});
  off.update(p);
  off.finish();
  EXPECT_EQ(std::ftell(f), 0L);  // not a terminal: nothing at all
  ProgressLine on(f, true, {600.0, 2000.0});
  on.update(p);
  on.update(p);  // within 200 ms: not redrawn
  EXPECT_EQ(on.redraws(), 1);
  std::fclose(f);
}

}  // namespace
}  // namespace gw::sim
