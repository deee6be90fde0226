gw_test(model_test SOURCES energy_model_test.cpp motor_map_test.cpp signal_timing_test.cpp DEPS gw_model)
