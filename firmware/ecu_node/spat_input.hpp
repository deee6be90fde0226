// SPaT over CAN (SpatLightK, 10 Hz, SAE J2735-like: phase, time to change, stop line, green
// and red durations) → the signal timing EcuApp plans with. A frame only says "phase P ends in
// ttc"; with the cycle = green + red that fixes the offset (green start) modulo the cycle.
// The frame's resolutions (ttc and durations 0.1 s, stop line 1 m) make an unchanged light
// look slightly different, so a light counts as changed only beyond them.
#pragma once

#include "firmware/model/signal_timing.hpp"

namespace gw::fw {

struct SpatSample {
  bool valid = false;
  bool green = false;         // DBC Phase 1 = Green; 0 = Red (Yellow/Dark are not sent: yellow is absorbed)
  double time_to_change_s = 0.0;
  double stop_line_m = 0.0;
  double green_s = 0.0;
  double red_s = 0.0;
};

// The timing the sample describes at now_s (offset in [0, cycle)).
gw::model::SignalTiming timing_from_spat(const SpatSample& s, double now_s);

// Equal within the SPaT resolutions: stop line ±0.5 m, durations ±0.05 s, offset ±0.1 s
// (circular over the cycle). Tolerances are a little wider than half an LSB for rounding.
bool same_signal_timing(const gw::model::SignalTiming& a, const gw::model::SignalTiming& b);

}  // namespace gw::fw
