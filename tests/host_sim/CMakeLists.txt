gw_test(host_sim_test SOURCES v2v_relay_test.cpp host_frames_test.cpp host_result_test.cpp tick_barrier_test.cpp DEPS gw_host_sim)
