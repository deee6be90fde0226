# tools/rt_latency_check.sh: runs (1 s) and prints its per-CPU table and verdict. A smoke
# test of the script's parsing of cyclictest's histogram; the figures are not judged.
add_test(NAME tools.rt_latency_check_reports
  COMMAND ${PROJECT_SOURCE_DIR}/tools/rt_latency_check.sh 1)
set_tests_properties(tools.rt_latency_check_reports PROPERTIES
  PASS_REGULAR_EXPRESSION "samples.*\n +0 +[1-9][0-9]* .*wake-ups >= one control period \\(10 ms\\) late: [0-9]+ in 1 s"
  TIMEOUT 60)
