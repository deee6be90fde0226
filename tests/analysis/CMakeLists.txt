gw_test(gw_analysis_tests SOURCES test_stability.cpp test_gamma_vs_firmware.cpp
  DEPS gw_analysis gw_control)
