gw_test(gw_analysis_tests SOURCES test_stability.cpp test_gamma_vs_firmware.cpp test_plot_stability.cpp
  DEPS gw_analysis gw_control)
# The plot test runs tools/plot_stability.py with Debian's interpreter (matplotlib).
target_compile_definitions(gw_analysis_tests PRIVATE
  GW_SYSTEM_PYTHON="${GREENWAVE_SYSTEM_PYTHON}" GW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
