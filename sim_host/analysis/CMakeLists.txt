# Internal and string stability of the PID-CACC (paper §3.2, Ploeg et al. 2011): poles of the
# follower loop (continuous and 10 ms discrete) and |Γ(jω)| from predecessor to follower.
gw_host_library(gw_analysis SOURCES stability_analysis.cpp stability_report.cpp
  DEPS gw_model Eigen3::Eigen fmt::fmt)
