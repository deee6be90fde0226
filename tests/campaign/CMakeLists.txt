# The campaign runner (tools/campaign) on the short scenario: local pool against a real Dask
# scheduler with two workers on 127.0.0.1, resume, interrupt, timeout and crash rows.
add_test(NAME campaign.runner
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.py --greenwave $<TARGET_FILE:greenwave>)
set_tests_properties(campaign.runner PROPERTIES TIMEOUT 600
  ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
