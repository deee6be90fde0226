gw_test(gw_e2e_test SOURCES e2e_test.cpp DEPS gw_e2e)
