# Eco-CACC strategy (paper §3.3): follower prediction, Conditions 1 and 2, profiles.
gw_firmware_library(gw_strategy SOURCES motion_profile.cpp lag_model.cpp follower_prediction.cpp role_decision.cpp
  min_arrival.cpp platoon_window.cpp
  DEPS gw_model gw_control gw_planner)
