#include "firmware/ecu_node/plan_transfer.hpp"

#include <new>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/app/profile_table.hpp"

namespace gw::fw {

namespace {

void sat_inc(std::uint32_t& c) {
  if (c < UINT32_MAX) ++c;
}

// The plan channels of docs/bus_protocol.md: we receive the predecessor's plan on 0x600 and
// flow-control it on 0x601; we send ours on 0x602 and get its flow control on 0x603.
// fd: CAN FD frames of TX_DL kPlanTxDlFd with BRS (our FC goes out as a CAN FD frame too);
// else classic 8-byte frames. Both padded (0xCC): the DBC's plan messages have fixed lengths.
void set_link(isotp::Config& c, bool fd) {
  c.padding = true;
  c.fd = fd;
  c.tx_dl = fd ? kPlanTxDlFd : isotp::kCanDl;
  c.brs = true;
}

isotp::Config rx_config(bool free_running_clock, bool fd) {
  isotp::Config c;
  c.rx_id = dbc::IsoTpPlanRx::kId;
  c.tx_id = dbc::IsoTpPlanRxFc::kId;
  set_link(c, fd);
  c.block_size = 0;  // one FC per transfer; pacing is by STmin / frames per release
  c.st_min_raw = free_running_clock ? (fd ? kRealtimeStMinRawFd : kRealtimeStMinRaw) : 0;
  c.max_frames_per_poll = kPlanCfPerTick;
  return c;
}

isotp::Config tx_config(bool fd) {
  isotp::Config c;
  c.tx_id = dbc::IsoTpPlanTx::kId;
  c.rx_id = dbc::IsoTpPlanTxFc::kId;
  set_link(c, fd);
  c.max_frames_per_poll = kPlanCfPerTick;
  return c;
}

}  // namespace

PlanTransfer::PlanTransfer(hal::CanPort& port)
    : port_(&port),
      rx_(rx_config(false, false), port, rx_buf_, sizeof(rx_buf_)),
      tx_(tx_config(false), port, tx_fc_buf_, sizeof(tx_fc_buf_)) {}

void PlanTransfer::init(bool free_running_clock, bool fd) {
  // The channels fix their configuration at construction (isotp::Channel is not assignable);
  // the STmin our receiver announces depends on the clock and the link layer (classic / CAN
  // FD) on the scenario, so they are rebuilt in place.
  // Placement new: no heap, the storage is the member itself; the destructor is trivial.
  rx_.~Channel();
  new (&rx_) isotp::Channel(rx_config(free_running_clock, fd), *port_, rx_buf_, sizeof(rx_buf_));  // init-only placement, no heap
  tx_.~Channel();
  new (&tx_) isotp::Channel(tx_config(fd), *port_, tx_fc_buf_, sizeof(tx_fc_buf_));  // init-only placement, no heap
  // The state (≈ 89 KB: a trajectory table and a profile) is value-initialised in place:
  // `s_ = {}` would build the zeroed State as a temporary on the caller's stack first, which
  // an MCU's 8 KiB main stack does not hold.
  s_.~State();
  new (&s_) State{};
}

void PlanTransfer::queue(const hal::CanFrame& f) {
  if (!s_.queue.push_back(f)) sat_inc(s_.counters.isotp_queue_overflows);
}

bool PlanTransfer::step(std::uint64_t now, const EcuApp& app, bool auto_send) {
  bool fc_polled = false;
  for (const hal::CanFrame& f : s_.queue) {
    if (f.id == dbc::IsoTpPlanRx::kId) {
      (void)rx_.on_frame(f, now);
    } else if (f.id == dbc::IsoTpPlanTxFc::kId) {
      // A CTS makes the sender poll at once (up to kPlanCfPerTick CFs): no second poll then.
      fc_polled = tx_.on_frame(f, now) || fc_polled;
    }
  }
  s_.queue.clear();
  rx_.receiver().poll(now);
  const isotp::ReceiverStats& rs = rx_.receiver().stats();
  const std::uint32_t aborts = rs.timeouts_cr + rs.wrong_sn + rs.unexpected_pdu + rs.overflows + rs.wft_overruns;
  if (aborts != s_.rx_abort_total) {
    s_.counters.plan_rx_isotp_errors += aborts - s_.rx_abort_total;
    s_.rx_abort_total = aborts;
  }
  const bool replaced = rx_.receiver().has_message() && on_received(now, app);
  if (auto_send && !s_.tx_started && app.plan_phase() == PlanPhase::ready) start_tx(now, app);
  if (!fc_polled) tx_.sender().poll(now);
  if (s_.tx_busy && !tx_.sender().busy()) on_tx_end(now);
  if (s_.tx_retry.take_due(now)) {
    sat_inc(s_.counters.plan_tx_retries);
    if (tx_.sender().start(tx_buf_, s_.tx_size, now)) {
      s_.tx_busy = true;
    } else {
      sat_inc(s_.counters.plan_tx_failed);
    }
  }
  return replaced;
}

void PlanTransfer::on_tx_end(std::uint64_t now) {
  s_.tx_busy = false;
  const isotp::Result r = tx_.sender().result();
  s_.counters.last_plan_tx_result = r;
  switch (s_.tx_retry.on_end(r, now, kPlanTxRetry)) {
    case isotp::TransferRetry::Verdict::done: sat_inc(s_.counters.plan_tx_ok); return;
    case isotp::TransferRetry::Verdict::retry: return;  // restarted by step() after the back-off
    case isotp::TransferRetry::Verdict::give_up: sat_inc(s_.counters.plan_tx_failed); return;
  }
}

// The predecessor's table: CRC-checked by deserialize. A bad one is counted and dropped; the
// node keeps waiting (EcuStatus stays Standby) and the host's planning-phase timeout names it
// (docs/bus_protocol.md "Plan transfer"). Only the first good table is used (EcuApp decides
// its role once), except in the platoon leader plan's rounds, where each round's table
// replaces the last.
bool PlanTransfer::on_received(std::uint64_t now, const EcuApp& app) {
  const TableError e = s_.table.deserialize(rx_.receiver().data(), rx_.receiver().size());
  rx_.receiver().release(now);
  if (e != TableError::ok) {
    s_.counters.last_table_error = e;
    sat_inc(s_.counters.plan_rx_bad);
    return false;
  }
  if (s_.have_pred && !app.platoon().in_round) return false;
  const bool later_round = s_.have_pred;
  if (s_.table.count() < 2) {  // nothing a follower could predict on
    s_.counters.last_table_error = TableError::empty;
    sat_inc(s_.counters.plan_rx_bad);
    return false;
  }
  // The same conversion the in-process run uses (firmware/app/profile_table.hpp): both see
  // exactly the numbers of the predecessor's fixed-point table.
  profile_from_table(s_.table, s_.pred_profile);
  s_.have_pred = true;
  sat_inc(s_.counters.plan_rx_ok);
  return later_round;
}

// The table EcuApp publishes for its successor (a leader's DP plan from the trajectory cache,
// a follower's predicted profile), serialised as it is.
void PlanTransfer::start_tx(std::uint64_t now, const EcuApp& app) {
  s_.tx_started = true;
  std::size_t written = 0;
  const TrajectoryTable* t = app.active_table();
  const TableError e = t != nullptr ? t->serialize(tx_buf_, sizeof(tx_buf_), &written) : TableError::empty;
  if (e != TableError::ok) {
    s_.counters.last_table_error = e;
    sat_inc(s_.counters.plan_tx_failed);
    return;
  }
  s_.tx_size = static_cast<std::uint32_t>(written);
  s_.tx_retry.begin();
  if (tx_.sender().start(tx_buf_, s_.tx_size, now)) {
    s_.tx_busy = true;
    sat_inc(s_.counters.plan_tx_started);
  } else {
    sat_inc(s_.counters.plan_tx_failed);
  }
}

}  // namespace gw::fw
