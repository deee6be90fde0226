# The figures' styles on their matplotlib objects: distinct colour-blind-safe lines per vehicle
# and channel, leaders marked, red phases hatched, the histograms side by side, units on axes.
add_test(NAME plots.styles
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_style_test.py ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(plots.styles PROPERTIES TIMEOUT 120)
