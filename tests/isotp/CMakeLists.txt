gw_test(isotp_test SOURCES isotp_pci_test.cpp isotp_sender_test.cpp isotp_receiver_test.cpp isotp_transfer_test.cpp
        isotp_fd_test.cpp isotp_retry_test.cpp
        DEPS gw_isotp gw_hal_inproc gw_traj_cache)
