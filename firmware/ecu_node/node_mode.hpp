// What the node is doing, as the DBC's value tables name it: the Mode of SpeedCommand and
// EcuStatus (one table, dbc::Mode) and the Role of the V2V beacon, derived from that mode.
// The one place that maps the application's state to them.
#pragma once

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/app/ecu_app.hpp"
#include "firmware/control/cacc_controller.hpp"

namespace gw::fw {

// Before the plan is ready (and in every Hold release): SafeStop when planning failed, else
// Standby.
constexpr dbc::Mode not_ready_mode(PlanPhase phase) {
  return phase == PlanPhase::failed ? dbc::Mode::safe_stop : dbc::Mode::standby;
}

// A released node. `recovering`: a restarted initial leader stopping on its radar while it
// re-plans (EcuApp::recovering) is on ACC. Ready: DpTracking for a leader, else what the
// CACC runs (Acc when it has fallen back to radar-only following, Cacc otherwise).
constexpr dbc::Mode node_mode(PlanPhase phase, bool recovering, DriveMode drive, CaccMode cacc) {
  if (phase == PlanPhase::failed) return dbc::Mode::safe_stop;
  if (phase != PlanPhase::ready) return recovering ? dbc::Mode::acc : not_ready_mode(phase);
  if (drive == DriveMode::leader) return dbc::Mode::dp_tracking;
  return cacc == CaccMode::acc ? dbc::Mode::acc : dbc::Mode::cacc;
}

// The beacon's Role for a node in `mode`.
constexpr dbc::Role beacon_role(dbc::Mode mode) {
  switch (mode) {
    case dbc::Mode::dp_tracking: return dbc::Role::leader;
    case dbc::Mode::cacc: return dbc::Role::follower;
    case dbc::Mode::acc: return dbc::Role::acc_fallback;
    case dbc::Mode::standby:
    case dbc::Mode::safe_stop: break;
  }
  return dbc::Role::standby;
}

}  // namespace gw::fw
