gw_host_library(gw_plant SOURCES vehicle_plant.cpp DEPS gw_model Eigen3::Eigen)
