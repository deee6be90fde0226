// One ISO-TP connection (normal addressing): a sender and a receiver on a tx/rx CAN ID
// pair. The application reads the bus itself (the 10 ms task's CAN RX) and hands frames
// with rx_id to on_frame(); poll() drives timers and pacing with bounded work per call.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/isotp/isotp_receiver.hpp"
#include "firmware/isotp/isotp_sender.hpp"

namespace gw::fw::isotp {

class Channel {
 public:
  Channel(const Config& cfg, hal::CanPort& port, std::uint8_t* rx_buffer, std::uint32_t rx_capacity)
      : cfg_(cfg), sender_(cfg_, port), receiver_(cfg_, port, rx_buffer, rx_capacity) {}
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  // True if the frame was for this channel (rx_id and ID type match).
  bool on_frame(const hal::CanFrame& f, std::uint64_t now_us) {
    if (f.id != cfg_.rx_id || f.extended != cfg_.extended_ids) return false;
    if (f.len > 0 && pci_type(f.data[0]) == PciType::flow_control) {
      sender_.on_flow_control(f, now_us);
    } else {
      receiver_.on_frame(f, now_us);
    }
    return true;
  }
  void poll(std::uint64_t now_us) {
    receiver_.poll(now_us);
    sender_.poll(now_us);
  }

  Sender& sender() { return sender_; }
  Receiver& receiver() { return receiver_; }
  const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  Sender sender_;
  Receiver receiver_;
};

// A channel with its receive buffer inline: fixed RAM, visible in sizeof.
template <std::uint32_t kRxCapacity>
class Endpoint {
 public:
  Endpoint(const Config& cfg, hal::CanPort& port) : channel_(cfg, port, rx_buffer_, kRxCapacity) {}
  Channel& channel() { return channel_; }

 private:
  std::uint8_t rx_buffer_[kRxCapacity] = {};
  Channel channel_;
};

// A general endpoint's receive capacity (greenwave-isotp, the ISO-TP tests): 32 KiB holds the
// largest serialised plan table (kMaxSerializedTableBytes, traj_cache/trajectory_table.hpp)
// with room to spare; the ECU's plan transfer sizes its own buffers to that table exactly
// (ecu_node/plan_transfer.hpp). The protocol state itself must stay small (it includes one
// held-off FF of up to 64 bytes, a CAN FD frame).
inline constexpr std::uint32_t kPlanRxCapacity = 32768;
inline constexpr std::size_t kChannelStateBudget = 320;
static_assert(sizeof(Channel) <= kChannelStateBudget, "ISO-TP channel state over budget");
static_assert(sizeof(Endpoint<kPlanRxCapacity>) <= kPlanRxCapacity + kChannelStateBudget,
              "ISO-TP plan endpoint over budget");

}  // namespace gw::fw::isotp
