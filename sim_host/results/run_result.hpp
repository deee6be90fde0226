// Everything a run produces, independent of how it was run (in-process or over a bus).
#pragma once

#include <string>
#include <vector>

#include "firmware/model/signal_timing.hpp"
#include "sim_host/results/vehicle_metrics.hpp"

namespace gw::sim {

struct TimeSeriesSample {
  double t_s = 0.0;
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
  double u_mps2 = 0.0;
  double energy_wh = 0.0;
  double gap_m = 0.0;  // to the predecessor; NaN for the first vehicle
};

struct RunResult {
  std::string scenario;
  std::string controller;  // what drove the vehicles, printed with every table
  std::string transport = "inproc";
  double simulated_s = 0.0;
  // Collisions the plant itself detected (SUMO: with any vehicle, platoon or not; the built-in
  // plant detects none), beside the platoon collisions of the per-vehicle metrics.
  int plant_collisions = 0;
  // The plant's report lines (Plant::report: what SUMO's background traffic did), printed
  // after the table; empty without traffic.
  std::vector<std::string> plant_report;
  double route_length_m = 0.0;
  std::vector<gw::model::SignalTiming> lights;  // for figures and reports
  std::vector<VehicleResult> vehicles;
  // Per vehicle, at the recording rate, up to and including the tick it crosses the route end.
  std::vector<std::vector<TimeSeriesSample>> series;
  // false when the run stopped early (interrupted, an ECU lost, a timeout): the figures are
  // those up to simulated_s, and incomplete_reason says why.
  bool complete = true;
  std::string incomplete_reason;

  double avg_energy_wh() const;
  double avg_travel_time_s() const;
};

}  // namespace gw::sim
