gw_test(plant_test SOURCES vehicle_plant_test.cpp DEPS gw_plant)
