#include "hal/socketcan/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/socketcan/socketcan_convert.hpp"

namespace gw::hal {
namespace {

class SocketCanPort final : public CanPort {
 public:
  SocketCanPort(int fd, bool fd_capable) : fd_(fd), fd_capable_(fd_capable) {}
  ~SocketCanPort() override { close(fd_); }
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  Status send(const CanFrame& f) override {
    if (validate_frame(f) != FrameError::none || (f.fd && !fd_capable_)) {
      ++state_.dropped;
      return Status::invalid_frame;
    }
    if (state_.level == ErrorLevel::bus_off) return Status::bus_off;
    ssize_t n = 0;
    if (f.fd) {
      const canfd_frame k = socketcan::to_canfd_frame(f);
      n = write(fd_, &k, sizeof k);
    } else {
      const can_frame k = socketcan::to_can_frame(f);
      n = write(fd_, &k, sizeof k);
    }
    if (n >= 0) return Status::ok;
    ++state_.tx_errors;
    return errno == ENOBUFS || errno == EAGAIN ? Status::tx_buffer_full : Status::io_error;
  }

  Status receive(CanFrame& f, std::uint64_t timeout_us) override {
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      const int wait_ms = timeout_us == 0 ? 0 : static_cast<int>((timeout_us + 999) / 1000);
      const int rc = poll(&p, 1, wait_ms);
      if (rc == 0) return Status::timeout;
      if (rc < 0) return errno == EINTR ? Status::timeout : Status::io_error;
      canfd_frame k{};
      char control[CMSG_SPACE(sizeof(std::uint32_t))] = {};
      iovec iov{&k, sizeof k};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
      if (n < 0) return errno == EAGAIN ? Status::timeout : Status::io_error;
      read_drop_count(msg);
      const char* reason = "";
      bool ok = false;
      if (static_cast<std::size_t>(n) == CAN_MTU) {
        can_frame classic{};
        std::memcpy(&classic, &k, CAN_MTU);
        if (socketcan::is_error_frame(classic.can_id)) {
          socketcan::apply_error_frame(classic, state_);
          continue;
        }
        ok = socketcan::from_can_frame(classic, f, &reason);
      } else if (static_cast<std::size_t>(n) == CANFD_MTU) {
        ok = socketcan::from_canfd_frame(k, f, &reason);
      }
      if (ok) return Status::ok;  // the kernel already applied the filters
      ++state_.dropped;
      if (timeout_us == 0) return Status::timeout;
    }
  }

  CanErrorState error_state() const override { return state_; }

 protected:
  Status apply_filters() override {
    can_filter k[kMaxFilters];
    for (std::size_t i = 0; i < filter_count(); ++i) k[i] = can_filter{filter(i).id, filter(i).mask};
    const auto bytes = static_cast<socklen_t>(sizeof(can_filter) * filter_count());
    return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filter_count() == 0 ? nullptr : k, bytes) == 0
               ? Status::ok
               : Status::io_error;
  }
  void apply_receive_own() override {
    const int on = receive_own() ? 1 : 0;
    setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on);
  }

 private:
  void read_drop_count(msghdr& msg) {
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t total = 0;  // cumulative drops of this socket's receive queue
        std::memcpy(&total, CMSG_DATA(c), sizeof total);
        state_.rx_overruns = total;
      }
    }
  }

  int fd_;
  bool fd_capable_;
  CanErrorState state_;
};

}  // namespace

std::unique_ptr<CanPort> open_socketcan_port(const std::string& ifname, std::string& error) {
  const std::string where = "socketcan: " + ifname + ": ";
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    error = where + "invalid interface name";
    return nullptr;
  }
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    error = where + std::strerror(errno) + (errno == EAFNOSUPPORT ? " (kernel without CONFIG_CAN? use ubus:)" : "");
    return nullptr;
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname.c_str(), ifname.size());
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    error = where + std::strerror(errno);
    close(fd);
    return nullptr;
  }
  const int ifindex = ifr.ifr_ifindex;
  // FD frames only if the interface carries them (MTU == CANFD_MTU), as candump does.
  bool fd_capable = ioctl(fd, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == static_cast<int>(CANFD_MTU);
  if (fd_capable) {
    const int on = 1;
    fd_capable = setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0;
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    error = where + "bind: " + std::strerror(errno);
    close(fd);
    return nullptr;
  }
  return std::make_unique<SocketCanPort>(fd, fd_capable);
}

}  // namespace gw::hal
