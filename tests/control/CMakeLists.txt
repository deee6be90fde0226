gw_test(gw_control_tests
  SOURCES test_cacc_continuous.cpp test_cacc_modes.cpp test_gap_guard.cpp test_radar_partner.cpp test_trajectory_tracker.cpp
  DEPS gw_control)
