gw_test(gw_scheduler_test SOURCES scheduler_test.cpp DEPS gw_scheduler)
