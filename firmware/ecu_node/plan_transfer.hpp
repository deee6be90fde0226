// The ECU's ISO-TP plan transfer (docs/bus_protocol.md "Plan transfer"): the predecessor's
// trajectory table in on 0x600 (flow control out on 0x601), the own table out on 0x602 (its
// flow control in on 0x603), through the firmware's ISO-TP stack (firmware/isotp). ISO-TP
// frames are queued as they are decoded and handled in the release's ISO-TP step, after the
// control TX (the bus protocol's order). Firmware rules: no heap; the buffers are inline.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/app/ecu_app.hpp"
#include "firmware/isotp/isotp_channel.hpp"
#include "firmware/isotp/isotp_retry.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "firmware/util/fixed_vector.hpp"
#include "hal/can_port.hpp"

namespace gw::fw {

// Lockstep plan-transfer pacing: our receiver announces BS = 0, STmin = 0 (no FC after the
// first), and the sender is polled once per release with at most this many frames per poll,
// so a channel carries ≤ kPlanCfPerTick · 135 bit per 10 ms of ISO-TP (21.6 % of 500 kbit/s
// at 8).
inline constexpr std::uint16_t kPlanCfPerTick = 8;
// Free-running clock: STmin announced by our receiver, the smallest that keeps a channel under
// its 50 % worst-case load budget with a plan transfer in both directions (can_dbc/README.md,
// tools/busload): classic CAN 2 ms (8-byte frames, 135 bit times), CAN FD 3 ms (64-byte
// frames with BRS at the DBC's GwDataBitrate, 202.75 bit times; 2 ms would load it 56.5 %).
inline constexpr std::uint8_t kRealtimeStMinRaw = 2;    // ISO 15765-2 §9.6.5.4: 0x02 = 2 ms
inline constexpr std::uint8_t kRealtimeStMinRawFd = 3;  // 0x03 = 3 ms
// CAN FD plan transfer: the largest TX_DL, the DBC's CAN FD plan message length.
inline constexpr std::uint8_t kPlanTxDlFd = dbc::IsoTpPlanTx::kDlc;
static_assert(dbc::IsoTpPlanTx::kIsFd && dbc::IsoTpPlanRx::kIsFd && dbc::IsoTpPlanRx::kDlc == kPlanTxDlFd,
              "the DBC's plan-transfer messages are CAN FD, both of the same length");
inline constexpr std::size_t kIsoTpQueueCapacity = 32;
// Plan-transfer restarts (firmware/isotp/isotp_retry.hpp: N_TIMEOUT_A, N_TIMEOUT_Bs and
// N_WFT_OVRN are transient; the table is sent again from its First Frame). Our choice, not the
// standard's: 3 restarts after the first attempt, each 100 ms (10 control periods) after the
// failed attempt ended, so a hop that loses its FF or FC gives up after 4 × N_Bs + 3 × 100 ms
// = 4.3 s, well inside the host's planning-phase limit. The back-off lets a receiver that did
// not run catch up (its N_Cr ends the half reception, or the new FF does).
inline constexpr std::uint8_t kPlanTxMaxRetries = 3;
inline constexpr std::uint32_t kPlanTxRetryBackoffUs = 100'000;
inline constexpr isotp::RetryRule kPlanTxRetry{kPlanTxMaxRetries, kPlanTxRetryBackoffUs};

// Saturating counters of the transfer (EcuNodeCounters carries them on).
struct PlanTransferCounters {
  std::uint32_t plan_rx_ok = 0;       // predecessor tables received, CRC-checked and handed over
  std::uint32_t plan_rx_bad = 0;      // received but failed deserialize (CRC, magic, length)
  // ISO-TP receptions aborted: N_Cr, wrong SN, overflow, N_WFT_OVRN, and a half-received
  // table dropped for a new First Frame (the sender's restart).
  std::uint32_t plan_rx_isotp_errors = 0;
  std::uint32_t plan_tx_started = 0;  // tables started (a restart is not a new table)
  std::uint32_t plan_tx_ok = 0;
  std::uint32_t plan_tx_retries = 0;  // restarts after a transient failure (kPlanTxRetry)
  std::uint32_t plan_tx_failed = 0;   // tables given up: final result, or transient after the last restart
  std::uint32_t isotp_queue_overflows = 0;
  TableError last_table_error = TableError::ok;
  isotp::Result last_plan_tx_result = isotp::Result::ok;
};

class PlanTransfer {
 public:
  // port: the node's channel (must outlive the transfer).
  explicit PlanTransfer(hal::CanPort& port);
  PlanTransfer(const PlanTransfer&) = delete;
  PlanTransfer& operator=(const PlanTransfer&) = delete;

  // Back to power-on state. STmin needs time that passes between frames: on a stepped clock
  // (lockstep) the channel is paced by frames per release instead, and our receiver asks for
  // none.
  // fd: the transfer in CAN FD frames (TX_DL kPlanTxDlFd, BRS), else classic 8-byte frames.
  void init(bool free_running_clock, bool fd = false);

  // An accepted ISO-TP frame of the release (FrameDecoder said iso_tp), for step().
  void queue(const hal::CanFrame& f);
  // The release's ISO-TP step: queued frames to the channels, a received table checked and
  // handed over, the own table (app.active_table) started once the app is ready (if
  // auto_send; else the caller sends with send_table), the sender polled (≤ kPlanCfPerTick
  // consecutive frames). Returns true when a later table replaced the predecessor's profile
  // (the platoon leader plan's rounds: EcuApp::on_round_table).
  bool step(std::uint64_t now_us, const EcuApp& app, bool auto_send = true);
  // Starts sending app.active_table() now.
  void send_table(std::uint64_t now_us, const EcuApp& app) { start_tx(now_us, app); }
  // Between releases / between DP slices: consecutive frames as STmin allows.
  void poll(std::uint64_t now_us) { tx_.sender().poll(now_us); }
  // A node restarted mid-run: its successor planned long ago, no table to send.
  void skip_tx() { s_.tx_started = true; }

  // A transfer runs (frames to pace between releases); a restart waiting for its back-off is
  // not busy: it starts in a release's step().
  bool busy() const { return s_.tx_busy; }
  // The predecessor's profile (the first good table), or null while none came.
  const MotionProfile* predecessor() const { return s_.have_pred ? &s_.pred_profile : nullptr; }
  const PlanTransferCounters& counters() const { return s_.counters; }

 private:
  // Returns true when the table replaced an earlier predecessor profile.
  bool on_received(std::uint64_t now_us, const EcuApp& app);
  void start_tx(std::uint64_t now_us, const EcuApp& app);
  // The sender's attempt ended: counted, and restarted per kPlanTxRetry.
  void on_tx_end(std::uint64_t now_us);

  hal::CanPort* port_;
  isotp::Channel rx_;
  isotp::Channel tx_;
  // Power-on state: reset as one by init().
  struct State {
    TrajectoryTable table{};
    MotionProfile pred_profile{};
    bool have_pred = false;
    bool tx_started = false;
    bool tx_busy = false;
    std::uint32_t tx_size = 0;  // the serialised table in tx_buf_, for a restart
    isotp::TransferRetry tx_retry{};
    std::uint32_t rx_abort_total = 0;
    FixedVector<hal::CanFrame, kIsoTpQueueCapacity> queue{};  // ISO-TP frames of this release
    PlanTransferCounters counters{};
  };
  State s_{};
  std::uint8_t rx_buf_[kMaxSerializedTableBytes] = {};
  std::uint8_t tx_buf_[kMaxSerializedTableBytes] = {};
  std::uint8_t tx_fc_buf_[8] = {};  // the TX channel's receiver never gets data (FC only)
};

}  // namespace gw::fw
