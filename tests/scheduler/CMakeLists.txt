gw_test(gw_scheduler_test SOURCES scheduler_test.cpp exec_profile_test.cpp DEPS gw_scheduler gw_hal_posix)
