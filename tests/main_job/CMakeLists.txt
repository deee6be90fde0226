# The main job's script (tools/run_main_job.sh) on a clean build folder, reduced to the short
# scenarios but through every step, and with one step made to fail. Builds the release preset's
# targets from nothing: the longest part of the test.
add_test(NAME main_job.every_step
  COMMAND /usr/bin/env bash ${CMAKE_CURRENT_SOURCE_DIR}/main_job_test.sh ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(main_job.every_step PROPERTIES LABELS main_job TIMEOUT 1800 RUN_SERIAL TRUE)
