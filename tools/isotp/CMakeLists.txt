gw_executable(greenwave-isotp SOURCES greenwave_isotp.cpp DEPS gw_isotp gw_hal_factory)
