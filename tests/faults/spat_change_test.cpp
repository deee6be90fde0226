// SPaT phase change mid-run (--faults spat.change_*): the light's program changes at 5 s so
// that the initial leader's plan, made for the old program, would reach the light in red.
// Every ECU must see the change in the SPaT frames; the leader re-plans, the others guard the
// changed light; nobody runs the red (judged by the program in force at the crossing) and
// nobody collides. In lockstep, on in-process ECUs and on ECU processes over ubus.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/faults/faulted_run.hpp"

namespace {

using namespace gw::test;

// The short scenario's light: 300 m, green 40 s, red 30 s, green from t = 0.
constexpr double kGreen = 40.0, kRed = 30.0, kCycle = kGreen + kRed;
constexpr double kChangeT = 5.0;

bool green_at(double t, double offset) {
  double x = std::fmod(t - offset, kCycle);
  if (x < 0) x += kCycle;
  return x < kGreen;
}

// The fault-free arrival of the leader at the light, and a shift that puts it 15 s into the
// new program's red.
double shift_into_red(double arrival) { return std::fmod(arrival - (kGreen + 15.0) + 2 * kCycle, kCycle); }

void expect_replanned_and_safe(const Faulted& r, double shift, double leader_arrival_before, const std::string& what) {
  ASSERT_EQ(r.code, 0) << what << "\n" << r.out;
  const auto& change = r.report["faults"]["spat_change"];
  EXPECT_DOUBLE_EQ(change["t_s"].get<double>(), kChangeT) << what;
  ASSERT_EQ(change["lights"].size(), 1U) << what;
  EXPECT_NEAR(change["lights"][0]["after"]["offset_s"].get<double>(), shift, 1e-9) << what;
  // Every ECU detected the change from the SPaT frames, the initial leader re-planned.
  const auto& ecus = r.report["ecus"];
  ASSERT_EQ(ecus.size(), 5U) << what;
  for (const auto& e : ecus) EXPECT_GE(e["timing"]["counters"]["spat_changes"].get<int>(), 1) << what << " " << e["node"];
  EXPECT_GE(ecus[0]["timing"]["counters"]["spat_replans"].get<int>(), 1) << what;
  // The leader now passes in the new green, not at its old time; nobody crosses in red.
  const auto& v1 = r.summary["vehicles"][0];
  const double arrival = v1["light_arrival_s"][0].get<double>();
  EXPECT_TRUE(green_at(arrival, shift)) << what << " leader at " << arrival;
  EXPECT_GT(std::fabs(arrival - leader_arrival_before), 5.0) << what;
  EXPECT_EQ(total(r.summary, "red_crossings"), 0) << what;
  EXPECT_EQ(total(r.summary, "collisions"), 0) << what;
  for (const auto& v : r.summary["vehicles"]) {
    EXPECT_TRUE(v["finished"].get<bool>()) << what << " " << v["index"];
    // Each vehicle's crossing is green in the program in force then (the old one before 5 s).
    const double t = v["light_arrival_s"][0].get<double>();
    EXPECT_TRUE(green_at(t, t >= kChangeT ? shift : 0.0)) << what << " vehicle " << v["index"] << " at " << t;
  }
}

TEST(SpatChange, ThePlanThatWouldRunTheNewRedIsReplannedAndNobodyCrossesInRed) {
  const Faulted base = run("change_base", "");
  ASSERT_EQ(base.code, 0) << base.out;
  const double before = base.summary["vehicles"][0]["light_arrival_s"][0].get<double>();
  const double shift = shift_into_red(before);
  // The premise: under the new program the leader's old arrival is in red.
  ASSERT_FALSE(green_at(before, shift)) << before << " " << shift;
  const std::string f = fmt::format("spat.change_t={},spat.change_light=1,spat.change_shift_s={}", kChangeT, shift);
  const Faulted in = run("change_inproc", f);
  expect_replanned_and_safe(in, shift, before, "inproc");
  EXPECT_NE(in.out.find("replay: greenwave run"), std::string::npos);
  EXPECT_NE(in.out.find("spat.change_shift_s="), std::string::npos) << in.out;
  const Faulted ub = run("change_ubus", f, 1, "ubus");
  expect_replanned_and_safe(ub, shift, before, "ubus");
  for (const auto* r : {&base, &in, &ub}) cleanup(*r);
}

TEST(SpatChange, SpecErrorsAreRefused) {
  expect_refused("change_no_t", "spat.change_shift_s=10", "need spat.change_t");
  expect_refused("change_nothing", "spat.change_t=10", "give what changes");
  expect_refused("change_green", "spat.change_t=10,spat.change_green_s=300",
                 "spat.change_green_s='300': expects a duration in (0, 204.7] s");
}

}  // namespace
