// Driveline command supervision of the simulated vehicles: the driveline takes the ECU's
// SpeedCommand every control period (DBC GenMsgCycleTime); when none has arrived for
// kCommandTimeoutS (the ECU process is stopped, killed, restarting, or the bus is silent),
// it stops holding the last command and decelerates at kCommandLostDecelMps2 until
// commands arrive again, as a driver-assist driveline that loses its controller brings the
// vehicle to a controlled stop. Named defaults of ours: neither the paper nor the DBC sets
// them. 5 periods tolerate a late frame or two (real time) and a few dropped frames; −2 m/s²
// is a firm service brake within every bundled vehicle class's braking (accel_min −2.5 to
// −4 m/s²), so a healthy follower behind, on CACC or ACC, follows it.
#pragma once

namespace gw::sim {

inline constexpr double kCommandTimeoutS = 0.05;
inline constexpr double kCommandLostDecelMps2 = -2.0;

}  // namespace gw::sim
